//! The command line's grammar (clap derive): one variant per subcommand, each with the
//! arguments struct of its handler in `cli::<command>`.

use super::deferred::Deferred;
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "stallfit",
    version,
    about = "ONERA dynamic-stall fits and stall flutter"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// From measured loops to a flutter boundary, with a report folder
    ///
    /// Harmonics of every loop, the ONERA fit, linear flutter, limit-cycle branches and the
    /// boundary with the fitted model; tables, figures and an index.md with the provenance.
    /// With no manifests it runs on the bundled synthetic Table 6 loops.
    Pipeline(Deferred<super::pipeline::PipelineArgs>),
    /// Time-domain simulation of the wing (ONERA + modal structure, Dormand-Prince 5(4)).
    Simulate(Deferred<super::simulate::SimulateArgs>),
    /// Flutter analyses of a wing.
    Flutter {
        #[command(subcommand)]
        analysis: Deferred<super::flutter::FlutterCommand>,
    },
    /// Write the thesis's figures as SVG (7-9: root locus and U-g; 10-12: statics, limit
    /// cycles, flutter boundary).
    Figures(Deferred<super::figures::FiguresArgs>),
    /// Fourier harmonics (mean, sine and cosine) of measured loops, referenced to the pitch.
    Harmonics(Deferred<super::harmonics::HarmonicsArgs>),
    /// The manifest of a set of database runs: measured motion, k, Mach and Reynolds numbers
    /// of each (Glasgow `*_coeffs.dat` runs, or loop files with an alpha column).
    Manifest(Deferred<super::manifest::ManifestArgs>),
    /// Prediction error of a fit on cases it never saw: K-fold (or leave-one-case-out) on one
    /// set, or fit on one set and predict another.
    Validate(Deferred<super::validate::ValidateArgs>),
    /// Fit the ONERA model to harmonics (and a static polar) and write a fit file.
    Fit(Deferred<super::fit::FitArgs>),
    /// Synthetic loops from a fit file (phase or time history, or a traced loop).
    Synth(Deferred<super::model::SynthArgs>),
    /// C_L and C_M harmonics (or a reconstructed loop) of the 2-D ONERA model in pure pitch.
    Model(Deferred<super::model::ModelArgs>),
    /// Regenerate a table of the thesis: 1 (linear flutter), 3 (modal integrals), 5
    /// (parameters), 6 (cases), 7 (harmonics).
    Tables(Deferred<super::tables::TablesArgs>),
}

impl Command {
    /// Runs the command's handler.
    pub fn run(self) -> anyhow::Result<()> {
        match self {
            Command::Pipeline(a) => super::pipeline::run(a.0),
            Command::Simulate(a) => super::simulate::run(a.0),
            Command::Flutter { analysis } => super::flutter::run(analysis.0),
            Command::Figures(a) => super::figures::run(a.0),
            Command::Harmonics(a) => super::harmonics::run(a.0),
            Command::Fit(a) => super::fit::run(a.0),
            Command::Manifest(a) => super::manifest::run(a.0),
            Command::Validate(a) => super::validate::run(a.0),
            Command::Synth(a) => super::model::run_synth(a.0),
            Command::Model(a) => super::model::run(a.0),
            Command::Tables(a) => super::tables::run(a.0),
        }
    }
}
