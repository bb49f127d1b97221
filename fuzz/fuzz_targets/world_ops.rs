#![no_main]
// See pfc_fuzz::world_ops for the properties.
libfuzzer_sys::fuzz_target!(|data: &[u8]| pfc_fuzz::world_ops(data));
