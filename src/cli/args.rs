//! The command line's grammar (clap derive).

use super::io::*;
use clap::{Parser, Subcommand, ValueEnum};
use stallfit::aero::theodorsen::TheodorsenModel;
use std::path::PathBuf;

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

/// Where and how a data-producing command writes.
#[derive(Clone, Copy, ValueEnum)]
pub enum Layout {
    /// phase_deg, alpha_deg, cl, cm
    Phase,
    /// time_s, alpha_deg, cl, cm (needs --semichord-m and --speed-mps)
    Time,
    /// alpha_deg, cl, cm for one cycle in traversal order
    Traced,
}

/// The wing and the airfoil model of a flutter analysis.
#[derive(Clone, Copy, ValueEnum)]
pub enum Theodorsen {
    /// C(p) = (0.55 p + 0.15) / (p + 0.15), as the thesis used
    SingleLag,
    /// C(k) = H1(k) / (H1(k) + i H0(k))
    Exact,
}

impl Theodorsen {
    pub fn model(self) -> TheodorsenModel {
        match self {
            Theodorsen::SingleLag => TheodorsenModel::THESIS_SINGLE_LAG,
            Theodorsen::Exact => TheodorsenModel::Exact,
        }
    }
}

#[derive(Subcommand)]
pub enum FlutterCommand {
    /// Limit-cycle branch (harmonic balance + Newton, continuation in amplitude).
    Lco {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Root angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        root_angle_deg: f64,
        /// Largest stall-station amplitude, degrees.
        #[arg(long, allow_negative_numbers = true, default_value_t = 16.0)]
        max_amplitude_deg: f64,
        /// Amplitude step, degrees.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
        step_deg: f64,
        /// Solution family to follow: torsion-dominated, or bending-type (near 3 Hz).
        #[arg(long, value_enum, default_value = "torsion")]
        family: FamilyArg,
        #[command(flatten)]
        output: Output,
    },
    /// Flutter boundary against root angle at a small amplitude.
    Boundary {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Root angles A:B:STEP in degrees.
        #[arg(long, default_value = "0:15:1")]
        root_angles_deg: String,
        /// Stall-station amplitude that defines the boundary, degrees.
        #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
        amplitude_deg: f64,
        /// Solution families: torsion, bending or both (one row per family and angle).
        #[arg(long, value_enum, default_value = "torsion")]
        family: BoundaryFamilyArg,
        /// Follow each family's cycle from its onset at the first angle by pseudo-arclength
        /// continuation in root angle, through turning points (an angle passed twice gets two
        /// rows), instead of searching for the lowest-speed cycle at every angle.
        #[arg(long)]
        continuation: bool,
        #[command(flatten)]
        output: Output,
    },
    /// Static aeroelastic equilibrium: mean angle at the stall station against speed.
    Statics {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Root angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        root_angle_deg: f64,
        /// Speeds A:B:STEP in m/s.
        #[arg(long, default_value = "1:30:0.5")]
        speeds_mps: String,
        #[command(flatten)]
        output: Output,
    },
    /// Linear flutter and divergence: Padé state space and U-g (Table 1 layout).
    Linear {
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Theodorsen function of the U-g rows (the Padé row is single-lag by construction).
        #[arg(long, value_enum, default_value = "single-lag")]
        theodorsen: Theodorsen,
        /// Highest speed searched, m/s.
        #[arg(long, allow_negative_numbers = true, default_value_t = 60.0)]
        max_speed_mps: f64,
        #[command(flatten)]
        output: Output,
    },
}

#[derive(Subcommand)]
pub enum Command {
    /// From measured loops to a flutter boundary, with a report folder
    ///
    /// Harmonics of every loop, the ONERA fit, linear flutter, limit-cycle branches and the
    /// boundary with the fitted model; tables, figures and an index.md with the provenance.
    /// With no manifests it runs on the bundled synthetic Table 6 loops.
    Pipeline(crate::cli::pipeline::PipelineArgs),
    /// Time-domain simulation of the wing (ONERA + modal structure, Dormand-Prince 5(4)).
    Simulate(crate::cli::simulate::SimulateArgs),
    /// Flutter analyses of a wing.
    Flutter {
        #[command(subcommand)]
        analysis: FlutterCommand,
    },
    /// Write the thesis's figures as SVG (7-9: root locus and U-g; 10-12: statics, limit
    /// cycles, flutter boundary).
    Figures {
        /// Output folder (created if missing).
        #[arg(long, default_value = "figures")]
        out: PathBuf,
        /// Wing file (TOML); the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        /// Fit file (TOML) for Figures 10-12; the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Replace existing figure files.
        #[arg(long)]
        force: bool,
    },
    /// Fourier harmonics (mean, sine and cosine) of measured loops, referenced to the pitch.
    Harmonics {
        /// Loop files (CSV with a header: phase_deg or time_s or neither, alpha_deg, cl, cm...).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Mean angle of the motion, degrees (else from the alpha column).
        #[arg(long, allow_hyphen_values = true)]
        alpha0_deg: Option<f64>,
        /// Amplitude of the motion, degrees (else from the alpha column).
        #[arg(long, allow_hyphen_values = true)]
        alphav_deg: Option<f64>,
        /// Coefficient columns to analyse, comma-separated (default: all of cl, cm, cn, cd, cc, ct).
        #[arg(long, value_delimiter = ',')]
        column: Vec<String>,
        /// Number of harmonics.
        #[arg(long, default_value_t = 2)]
        harmonics: usize,
        /// Reduced frequency of the records, when known.
        #[arg(long, allow_negative_numbers = true)]
        k: Option<f64>,
        /// Semi-chord b in metres (with --speed-mps: k from a time history's frequency).
        #[arg(long, allow_negative_numbers = true)]
        semichord_m: Option<f64>,
        /// Flow speed U in m/s.
        #[arg(long, allow_negative_numbers = true)]
        speed_mps: Option<f64>,
        #[command(flatten)]
        output: Output,
    },
    /// Fit the ONERA model to harmonics (and a static polar) and write a fit file.
    Fit(crate::cli::fit::FitArgs),
    /// Synthetic loops from a fit file (phase or time history, or a traced loop).
    Synth {
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Mean angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        alpha0_deg: f64,
        /// Pitch amplitude, degrees.
        #[arg(long, allow_hyphen_values = true)]
        alphav_deg: f64,
        /// Reduced frequency.
        #[arg(long, allow_hyphen_values = true)]
        k: f64,
        /// Number of cycles (3; a traced loop is one).
        #[arg(long)]
        cycles: Option<usize>,
        /// Samples per cycle.
        #[arg(long, default_value_t = 64)]
        samples_per_cycle: usize,
        /// Standard deviation of Gaussian noise on cl and cm.
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
        noise: f64,
        /// Random jitter of the sample phases, as a fraction of the step (0 = uniform).
        #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
        jitter: f64,
        /// Seed of the random numbers.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Layout of the record.
        #[arg(long, value_enum, default_value = "phase")]
        layout: Layout,
        /// Semi-chord b in metres (time layout).
        #[arg(long, allow_negative_numbers = true)]
        semichord_m: Option<f64>,
        /// Flow speed U in m/s (time layout).
        #[arg(long, allow_negative_numbers = true)]
        speed_mps: Option<f64>,
        #[command(flatten)]
        output: Output,
    },
    /// C_L and C_M harmonics (or a reconstructed loop) of the 2-D ONERA model in pure pitch.
    Model {
        /// Fit file (TOML); the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Mean angle of attack, degrees.
        #[arg(long, allow_hyphen_values = true)]
        alpha0_deg: f64,
        /// Pitch amplitude, degrees (>= 0).
        #[arg(long, allow_hyphen_values = true)]
        alphav_deg: f64,
        /// Reduced frequency k = ω b / U (> 0).
        #[arg(long, allow_hyphen_values = true)]
        k: f64,
        /// Print N reconstructed loop points (phase, alpha, cl, cm) instead of harmonics.
        #[arg(long = "loop", value_name = "N")]
        loop_points: Option<usize>,
        #[command(flatten)]
        output: Output,
    },
    /// Regenerate a table of the thesis: 5 (parameters), 6 (cases), 7 (harmonics).
    Tables {
        /// Table number.
        #[arg(value_parser = ["1", "3", "5", "6", "7"])]
        number: String,
        /// Fit file (TOML) for Tables 5 and 7; the published Table 5 set when omitted.
        #[arg(long)]
        fit: Option<PathBuf>,
        /// Wing file (TOML) for Table 1; the thesis wing of Table 4 when omitted.
        #[arg(long)]
        wing: Option<PathBuf>,
        #[command(flatten)]
        output: Output,
    },
}

/// A solution family of the harmonic balance.
#[derive(Clone, Copy, ValueEnum)]
pub enum FamilyArg {
    Torsion,
    Bending,
}

impl FamilyArg {
    pub fn family(self) -> stallfit::flutter::branches::BranchFamily {
        match self {
            FamilyArg::Torsion => stallfit::flutter::branches::BranchFamily::Torsion,
            FamilyArg::Bending => stallfit::flutter::branches::BranchFamily::Bending,
        }
    }
}

/// The families of a boundary.
#[derive(Clone, Copy, ValueEnum)]
pub enum BoundaryFamilyArg {
    Torsion,
    Bending,
    Both,
}

impl BoundaryFamilyArg {
    pub fn families(self) -> Vec<stallfit::flutter::branches::BranchFamily> {
        use stallfit::flutter::branches::BranchFamily::{Bending, Torsion};
        match self {
            BoundaryFamilyArg::Torsion => vec![Torsion],
            BoundaryFamilyArg::Bending => vec![Bending],
            BoundaryFamilyArg::Both => vec![Torsion, Bending],
        }
    }
}
