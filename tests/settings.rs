//! Every settings struct reads from TOML with its defaults for what is left out, refuses keys
//! it does not know, and says which value is wrong through `validate()`.

use stallfit::aero::SynthSettings;
use stallfit::fit::dynamic::{DynamicFitSettings, FitParameter};
use stallfit::flutter::branches::BranchSettings;
use stallfit::flutter::floquet::FloquetSettings;
use stallfit::flutter::linear::LinearSettings;
use stallfit::flutter::simulate::SimulationSettings;
use stallfit::numeric::newton::NewtonSettings;
use stallfit::pipeline::PipelineSettings;
use stallfit::signal::extract::ExtractionSettings;

/// An empty TOML text is the defaults, and the defaults are valid.
#[test]
fn an_empty_text_is_the_defaults() {
    macro_rules! defaults {
        ($($t:ty),*) => {$(
            let read: $t = toml::from_str("").unwrap();
            assert_eq!(read, <$t>::default(), stringify!($t));
            read.validate().unwrap();
        )*};
    }
    defaults!(
        ExtractionSettings,
        DynamicFitSettings,
        SynthSettings,
        FloquetSettings,
        LinearSettings,
        SimulationSettings,
        BranchSettings,
        NewtonSettings
    );
    // (No PartialEq: it holds a fit table and a wing.)
    let pipeline: PipelineSettings = toml::from_str("").unwrap();
    pipeline.validate().unwrap();
    assert_eq!(
        pipeline.band_samples,
        PipelineSettings::default().band_samples
    );
}

/// A key given overrides its default and leaves the others; the fit's parameters are read by
/// their names.
#[test]
fn a_key_given_overrides_its_default_only() {
    let b: BranchSettings = toml::from_str("max_speed_mps = 60.0").unwrap();
    assert_eq!(b.max_speed_mps.to_bits(), 60f64.to_bits());
    assert_eq!(
        b.tolerance.to_bits(),
        BranchSettings::default().tolerance.to_bits()
    );
    let f: DynamicFitSettings = toml::from_str("free = [\"alpha1\", \"r10\"]\nstarts = 3").unwrap();
    assert_eq!(f.free, vec![FitParameter::Alpha1, FitParameter::R10]);
    assert_eq!(f.starts, 3);
    assert_eq!(f.seed, DynamicFitSettings::default().seed);
}

/// An unknown key is refused with its name; a wrong value is named by `validate()`.
#[test]
fn unknown_keys_and_wrong_values_are_named() {
    let e = toml::from_str::<LinearSettings>("max_speed = 60.0")
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_speed"), "{e}");
    let e = toml::from_str::<DynamicFitSettings>("free = [\"alpha9\"]")
        .unwrap_err()
        .to_string();
    assert!(e.contains("alpha9"), "{e}");
    macro_rules! refused {
        ($($t:ty: $text:expr => $name:expr),* $(,)?) => {$(
            let read: $t = toml::from_str($text).unwrap();
            let e = read.validate().unwrap_err().to_string();
            assert!(e.contains($name), "{}: {e}", $text);
        )*};
    }
    refused!(
        BranchSettings: "tolerance = -1.0" => "tolerance",
        BranchSettings: "max_speed_mps = 0.0" => "max_speed_mps",
        NewtonSettings: "max_iterations = 0" => "max_iterations",
        SynthSettings: "samples_per_cycle = 2" => "samples_per_cycle",
        FloquetSettings: "max_iterations = 0" => "max_iterations",
    );
}
