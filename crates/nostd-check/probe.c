/* Runs the no_std staticlib on the host: scripts/check-nostd.sh links it with this file.
 *
 * The precompiled `alloc` in the Rust sysroot still names the unwinding personality routine,
 * although nothing can unwind with panic = "abort"; the stub below satisfies the linker and is
 * never called. */
#include <math.h>
#include <stdio.h>

float pfc_nostd_probe(float rho);

void rust_eh_personality(void) {}

int main(void) {
    float lift = pfc_nostd_probe(1.225f);
    float thin = pfc_nostd_probe(0.6125f);
    printf("no_std probe: lift %.1f N at 1.225 kg/m3, %.1f N at 0.6125 kg/m3\n", lift, thin);
    /* The wings lift, and lift scales with density (the elevator and fin are small). */
    if (!(isfinite(lift) && lift > 1000.0f)) return 1;
    if (!(fabsf(thin / lift - 0.5f) < 0.05f)) return 2;
    return 0;
}
