#![no_main]
// See pfc_fuzz::toml_definition for the properties.
libfuzzer_sys::fuzz_target!(|data: &[u8]| pfc_fuzz::toml_definition(data));
