#![no_main]
// See pfc_fuzz::signal_decode for the properties.
libfuzzer_sys::fuzz_target!(|data: &[u8]| pfc_fuzz::signal_decode(data));
