#![no_main]
// See pfc_fuzz::model_step for the properties.
libfuzzer_sys::fuzz_target!(|data: &[u8]| pfc_fuzz::model_step(data));
