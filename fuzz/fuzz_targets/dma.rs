//! DMA master-curve tables and one-frequency temperature sweeps. A table that is read must
//! give positive finite frequencies and moduli (or temperatures).
#![no_main]
use libfuzzer_sys::fuzz_target;
use rubfric::io::dma::{read_dma, read_temperature_sweep};

fuzz_target!(|data: &[u8]| {
    if let Ok(t) = read_dma(data, 0.5) {
        for v in t.omega().iter().chain(&t.storage).chain(&t.loss) {
            assert!(*v > 0.0 && v.is_finite(), "{v}");
        }
        assert!(t.to_master_curve().is_ok());
    }
    if let Ok(t) = read_temperature_sweep(data, 0.5) {
        for v in t.temperature().iter().chain(&t.storage).chain(&t.loss) {
            assert!(*v > 0.0 && v.is_finite(), "{v}");
        }
        assert!(t.temperature().windows(2).all(|w| w[0] < w[1]));
    }
});
