//! `stallfit flutter linear|statics|lco|boundary`: flutter analyses of a wing.

use super::deferred::Deferred;
use super::io::*;
use anyhow::{bail, Result};
use clap::{Args, Subcommand, ValueEnum};
use stallfit::aero::theodorsen::TheodorsenModel;
use stallfit::flutter::branches::BranchFamily;
use stallfit::flutter::floquet::{boundary_stability, BranchStability};
use stallfit::flutter::multi_harmonic::{BalanceSettings, BalancedStability};
use stallfit::flutter::SolutionConditions;
use stallfit::report;

/// The analyses of `stallfit flutter`.
#[derive(Subcommand)]
pub enum FlutterCommand {
    /// Limit-cycle branch (harmonic balance + Newton, continuation in amplitude).
    Lco(Deferred<LcoArgs>),
    /// Flutter boundary against root angle at a small amplitude.
    Boundary(Deferred<BoundaryArgs>),
    /// Static aeroelastic equilibrium: mean angle at the stall station against speed.
    Statics(Deferred<StaticsArgs>),
    /// Linear flutter and divergence: Padé state space and U-g (Table 1 layout).
    Linear(Deferred<LinearArgs>),
}

/// Runs `stallfit flutter ...`.
pub fn run(command: FlutterCommand) -> Result<()> {
    match command {
        FlutterCommand::Lco(a) => lco(a.0),
        FlutterCommand::Boundary(a) => boundary(a.0),
        FlutterCommand::Statics(a) => statics(a.0),
        FlutterCommand::Linear(a) => linear(a.0),
    }
}

/// A solution family of the harmonic balance.
#[derive(Clone, Copy, ValueEnum)]
pub enum FamilyArg {
    Torsion,
    Bending,
}

impl FamilyArg {
    fn family(self) -> BranchFamily {
        match self {
            FamilyArg::Torsion => BranchFamily::Torsion,
            FamilyArg::Bending => BranchFamily::Bending,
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
    fn families(self) -> Vec<BranchFamily> {
        match self {
            BoundaryFamilyArg::Torsion => vec![BranchFamily::Torsion],
            BoundaryFamilyArg::Bending => vec![BranchFamily::Bending],
            BoundaryFamilyArg::Both => vec![BranchFamily::Torsion, BranchFamily::Bending],
        }
    }
}

/// The Theodorsen function of the U-g rows.
#[derive(Clone, Copy, ValueEnum)]
pub enum Theodorsen {
    /// C(p) = (0.55 p + 0.15) / (p + 0.15), as the thesis used
    SingleLag,
    /// C(k) = H1(k) / (H1(k) + i H0(k))
    Exact,
}

impl Theodorsen {
    fn model(self) -> TheodorsenModel {
        match self {
            Theodorsen::SingleLag => TheodorsenModel::THESIS_SINGLE_LAG,
            Theodorsen::Exact => TheodorsenModel::Exact,
        }
    }
}

/// The branch settings with the speed limit given on the command line.
fn branch_settings(max_speed_mps: f64) -> Result<stallfit::flutter::branches::BranchSettings> {
    let settings = stallfit::flutter::branches::BranchSettings {
        max_speed_mps,
        ..Default::default()
    };
    settings.validate()?;
    Ok(settings)
}

/// Arguments of `stallfit flutter lco`.
#[derive(Args)]
pub struct LcoArgs {
    #[command(flatten)]
    pub model: WingAndFit,
    /// Root angle of attack, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub root_angle_deg: f64,
    /// Largest stall-station amplitude, degrees.
    #[arg(long, allow_negative_numbers = true, default_value_t = 16.0)]
    pub max_amplitude_deg: f64,
    /// Amplitude step, degrees.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.5)]
    pub step_deg: f64,
    /// Solution family to follow: torsion-dominated, or bending-type (near 3 Hz).
    #[arg(long, value_enum, default_value = "torsion")]
    pub family: FamilyArg,
    /// Highest speed searched for the onset and followed along the branch, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = stallfit::flutter::branches::BranchSettings::default().max_speed_mps)]
    pub max_speed_mps: f64,
    /// Leave out the cycles' stability (the Floquet multipliers of each cycle's time-domain
    /// orbit): its columns are then empty.
    #[arg(long)]
    pub no_stability: bool,
    #[command(flatten)]
    pub balance: BalanceArgs,
    #[command(flatten)]
    pub output: Output,
}

/// How a branch's cycles and their stability are found.
#[derive(Args)]
pub struct BalanceArgs {
    /// Harmonics of the balance: 1 is the thesis's (one harmonic of the structure, two of the
    /// stall equation); 2 or more balance every state of the time-domain system to that order,
    /// each row the cycle at the thesis row's stall-station amplitude (its speed found).
    #[arg(long, default_value_t = 1)]
    pub harmonics: usize,
    /// How each cycle's Floquet multipliers are found: shooting the time-domain orbit, or
    /// from a multi-harmonic balance of the cycle (of `--harmonics` harmonics, or 4 with the
    /// thesis's balance), by Hill's matrix or by the monodromy matrix along the balanced
    /// cycle. Default: shooting with the thesis's balance, monodromy above it.
    #[arg(long, value_enum)]
    pub stability: Option<StabilityMethod>,
}

/// How Floquet multipliers are found.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StabilityMethod {
    /// The periodic orbit by shooting, the monodromy matrix's eigenvalues.
    Shooting,
    /// Hill's matrix of the multi-harmonic balance.
    Hill,
    /// The monodromy matrix of the variational equations along the balanced cycle.
    Monodromy,
}

impl StabilityMethod {
    /// The study's stability setting for this method (the balance at its default order).
    pub fn for_study(self) -> stallfit::flutter::study::StudyStability {
        use stallfit::flutter::study::StudyStability;
        let settings = BalanceSettings::default();
        match self {
            StabilityMethod::Shooting => StudyStability::default(),
            StabilityMethod::Hill => StudyStability::Balanced {
                method: BalancedStability::Hill,
                settings,
            },
            StabilityMethod::Monodromy => StudyStability::Balanced {
                method: BalancedStability::Monodromy,
                settings,
            },
        }
    }
}

impl BalanceArgs {
    /// The multi-harmonic settings (`None` for the thesis's balance), refused when zero.
    fn rows(&self) -> Result<Option<BalanceSettings>> {
        if self.harmonics == 0 {
            bail!("--harmonics must be at least 1");
        }
        Ok((self.harmonics > 1).then(|| BalanceSettings::with_harmonics(self.harmonics)))
    }

    /// The method of the stability columns and, unless shooting, the balance's settings.
    fn stability(&self) -> Result<Option<(BalancedStability, BalanceSettings)>> {
        let rows = self.rows()?;
        let method = self.stability.unwrap_or(if rows.is_some() {
            StabilityMethod::Monodromy
        } else {
            StabilityMethod::Shooting
        });
        let settings = rows.unwrap_or_default();
        Ok(match method {
            StabilityMethod::Shooting => None,
            StabilityMethod::Hill => Some((BalancedStability::Hill, settings)),
            StabilityMethod::Monodromy => Some((BalancedStability::Monodromy, settings)),
        })
    }
}

/// Each boundary cycle's stability by `method` (shooting when `None`), unless left out.
fn stability_of(
    wing: &stallfit::structure::Wing,
    aero: stallfit::aero::AirfoilModel,
    points: &[stallfit::flutter::branches::RootAnglePoint],
    skip: bool,
    method: Option<(BalancedStability, BalanceSettings)>,
) -> BranchStability {
    if skip {
        return BranchStability::default();
    }
    match method {
        None => boundary_stability(wing, aero, points, &Default::default()),
        Some((m, s)) => stallfit::flutter::multi_harmonic::boundary_stability_by_balance(
            wing,
            &|_| aero,
            points,
            m,
            &s,
        ),
    }
}

/// Each boundary cycle's stability with the air loads at its speed's Mach number, by
/// `method` (shooting when `None`), unless left out.
fn matched_stability_of(
    wing: &stallfit::structure::Wing,
    fit: &stallfit::aero::FitTable,
    points: &[stallfit::flutter::branches::RootAnglePoint],
    skip: bool,
    method: Option<(BalancedStability, BalanceSettings)>,
) -> BranchStability {
    if skip {
        return BranchStability::default();
    }
    let aero_of = |p: &stallfit::flutter::branches::RootAnglePoint| {
        stallfit::flutter::matched_mach::model_at_speed(fit, wing, p.cycle.point.speed_mps)
    };
    match method {
        None => stallfit::flutter::floquet::boundary_stability_by(
            wing,
            &aero_of,
            points,
            &Default::default(),
        ),
        Some((m, s)) => stallfit::flutter::multi_harmonic::boundary_stability_by_balance(
            wing, &aero_of, points, m, &s,
        ),
    }
}

fn lco(a: LcoArgs) -> Result<()> {
    let (wing, fit) = a.model.load(
        "the branch's air loads are those at the Mach number of its onset's speed (matched), held along the branch",
    )?;
    let settings = branch_settings(a.max_speed_mps)?;
    let (branch, matched) =
        stallfit::flutter::matched_mach::matched_mach(&fit, &wing, "limit-cycle branch", |t| {
            let branch = stallfit::flutter::branches::limit_cycle_branch_ended(
                &wing,
                t.model(),
                a.root_angle_deg.to_radians(),
                a.max_amplitude_deg.to_radians(),
                a.step_deg.to_radians(),
                a.family.family(),
                &settings,
            )?;
            let onset = branch.points.first().map(|p| p.point.speed_mps);
            Ok((branch, onset))
        })?;
    if let Some(m) = matched {
        eprintln!("onset {m}");
    }
    let fit = matched.map_or(fit.clone(), |m| fit.at_mach(m.mach));
    if let Some(end) = &branch.end {
        eprintln!("{end}");
    }
    let solutions: Vec<SolutionConditions> =
        branch.points.iter().map(|p| (&p.point).into()).collect();
    for n in stallfit::flutter::outside_fitted_range(&fit, &wing, "limit-cycle branch", &solutions)
    {
        eprintln!("{n}");
    }
    let equations = stallfit::flutter::harmonic_balance::FlutterModel::new(
        &wing,
        fit.model(),
        a.root_angle_deg.to_radians(),
    )?;
    let (points, stability) = lco_rows_and_stability(&equations, branch.points, &a)?;
    emit(
        &report::tables::lco_table(&points, &stability),
        &a.output,
        &a.model.paths(),
    )
}

/// The branch's rows (the thesis's, or each taken to `--harmonics` harmonics) and their
/// stability by the method asked, with what a person should know printed.
fn lco_rows_and_stability(
    equations: &stallfit::flutter::harmonic_balance::FlutterModel,
    thesis: Vec<stallfit::flutter::branches::LimitCyclePoint>,
    a: &LcoArgs,
) -> Result<(
    Vec<stallfit::flutter::branches::LimitCyclePoint>,
    BranchStability,
)> {
    use stallfit::flutter::multi_harmonic as mh;
    let balanced = a.balance.stability()?;
    let (points, cycles) = match a.balance.rows()? {
        None => (thesis, None),
        Some(settings) => {
            let cycles = mh::balance_branch(equations, &thesis, &settings);
            eprintln!(
                "{}",
                mh::describe_convergence(equations, &cycles, &settings)
            );
            let (points, cycles) = mh::rows_of(&thesis, cycles);
            (points, Some(cycles))
        }
    };
    if a.no_stability {
        return Ok((points, BranchStability::default()));
    }
    let stability = match (&balanced, &cycles) {
        (Some((method, settings)), Some(cycles)) => {
            mh::balanced_branch_stability(equations, &points, cycles, *method, settings)
        }
        (Some((method, settings)), None) => {
            mh::branch_stability_by_balance(equations, &points, *method, settings)
        }
        (None, _) => {
            stallfit::flutter::floquet::branch_stability(equations, &points, &Default::default())
        }
    };
    if let Some((method, settings)) = &balanced {
        eprintln!(
            "multipliers: {} the cycle balanced to {} harmonics on {} samples a period{}",
            match method {
                BalancedStability::Hill => "Hill's matrix of",
                BalancedStability::Monodromy => "the monodromy matrix along",
            },
            settings.harmonics,
            settings.samples(),
            if a.balance.harmonics == 1 {
                " (more for a cycle slower than the torsion mode: 1.3 f_alpha / f)"
            } else {
                ""
            }
        );
    }
    eprintln!("{}", stability.describe(&points));
    Ok((points, stability))
}

/// Arguments of `stallfit flutter boundary`.
#[derive(Args)]
pub struct BoundaryArgs {
    #[command(flatten)]
    pub model: WingAndFit,
    /// Root angles A:B:STEP in degrees.
    #[arg(long, allow_hyphen_values = true, default_value = "0:15:1")]
    pub root_angles_deg: String,
    /// Stall-station amplitude that defines the boundary, degrees.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub amplitude_deg: f64,
    /// Solution families: torsion, bending or both (one row per family and angle).
    #[arg(long, value_enum, default_value = "torsion")]
    pub family: BoundaryFamilyArg,
    /// Follow each family's cycle from its onset at the first angle by pseudo-arclength
    /// continuation in root angle, through turning points (an angle passed twice gets two
    /// rows), instead of searching for the lowest-speed cycle at every angle.
    #[arg(long)]
    pub continuation: bool,
    /// Draw this many parameter sets from the fit's Gaussian (its recorded standard errors and
    /// correlations) and add the 5th, 50th and 95th percentiles of the onset speed and
    /// frequency at every root angle, and the share of draws with no onset.
    #[arg(long)]
    pub samples: Option<usize>,
    /// Seed of the draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Highest speed searched for each root angle's onset, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = stallfit::flutter::branches::BranchSettings::default().max_speed_mps)]
    pub max_speed_mps: f64,
    /// Leave out the boundary cycles' stability (their columns are then empty).
    #[arg(long)]
    pub no_stability: bool,
    #[command(flatten)]
    pub balance: BalanceArgs,
    #[command(flatten)]
    pub output: Output,
}

impl BoundaryArgs {
    /// The balanced method of the stability columns (`None`: shooting).
    fn stability_method(&self) -> Result<Option<(BalancedStability, BalanceSettings)>> {
        self.balance.stability()
    }
}

/// A family's boundary points taken to `--harmonics` harmonics (unchanged at 1), with the
/// root angles whose cycle did not converge added to `failed`.
fn rebalanced(
    a: &BoundaryArgs,
    wing: &stallfit::structure::Wing,
    fit: &stallfit::aero::FitTable,
    found: Vec<stallfit::flutter::branches::RootAnglePoint>,
    failed: &mut Vec<(f64, stallfit::Error)>,
) -> Result<Vec<stallfit::flutter::branches::RootAnglePoint>> {
    let Some(settings) = a.balance.rows()? else {
        return Ok(found);
    };
    let aero_of = |p: &stallfit::flutter::branches::RootAnglePoint| {
        stallfit::flutter::matched_mach::model_at_speed(fit, wing, p.cycle.point.speed_mps)
    };
    let needed = found
        .iter()
        .map(|p| {
            use stallfit::flutter::harmonic_balance::unknown as u;
            let x = &p.cycle.point.x;
            BalanceSettings::resolving_harmonics(x[u::REDUCED_FREQUENCY], x[u::K_ALPHA])
        })
        .max()
        .unwrap_or(0);
    if needed > settings.harmonics {
        eprintln!(
            "{} harmonics are too few for some of these cycles, slower than the torsion mode \
             (they need {needed}: `--harmonics {needed}`)",
            settings.harmonics
        );
    }
    let (rows, lost) =
        stallfit::flutter::multi_harmonic::balance_boundary(wing, &aero_of, found, &settings);
    failed.extend(lost);
    Ok(rows)
}

/// The parameter sets `--samples N` draws from the fit's covariance (`None` without it).
fn band_draws(
    fit: &stallfit::aero::FitTable,
    samples: Option<usize>,
    seed: u64,
) -> Result<Option<Vec<stallfit::aero::AirfoilModel>>> {
    Ok(match samples {
        Some(0) => bail!("--samples 0: at least one draw"),
        Some(n) => Some(
            stallfit::fit::uncertainty::draw_fit_tables(fit, n, seed)?
                .iter()
                .map(|t| t.model())
                .collect(),
        ),
        None => None,
    })
}

/// `flutter boundary --continuation`: one cycle of each family followed in root angle over
/// the grid's span, its step the grid's.
fn boundary_by_continuation(
    a: &BoundaryArgs,
    wing: &stallfit::structure::Wing,
    fit: &stallfit::aero::FitTable,
    angles: &[f64],
    settings: &stallfit::flutter::branches::BranchSettings,
) -> Result<()> {
    let (from, to) = (angles[0], angles[angles.len() - 1]);
    let step = if angles.len() > 1 {
        angles[1] - angles[0]
    } else {
        1f64.to_radians()
    };
    let mut families = Vec::new();
    for family in a.family.families() {
        let (branch, end) = stallfit::flutter::branches::root_angle_branch(
            wing,
            fit.model(),
            a.amplitude_deg.to_radians(),
            stallfit::flutter::branches::RootAngleGrid {
                from_rad: from,
                to_rad: to,
                step_rad: step,
            },
            family,
            settings,
        )?;
        if let Some(e) = end {
            eprintln!("{} family: {e}", family.name());
        }
        let stability = stability_of(
            wing,
            fit.model(),
            &branch,
            a.no_stability,
            a.stability_method()?,
        );
        families.push((branch, stability));
    }
    let rows: Vec<_> = families.iter().map(|(p, s)| (p.as_slice(), s)).collect();
    emit(
        &report::tables::with_missing_angles(report::tables::boundary_table(&rows), &[], &[]),
        &a.output,
        &a.model.paths(),
    )
}

/// The boundary rows a search found, every family's, with what the table says beside them.
#[derive(Default)]
struct SearchedBoundary {
    /// Per family, its boundary points.
    found_families: Vec<Vec<stallfit::flutter::branches::RootAnglePoint>>,
    /// The band of each found point, in order (with `--samples`).
    bands: Vec<Option<stallfit::flutter::branches::BoundaryBand>>,
    /// A note per found point where the band holds another family's draws.
    notes: Vec<String>,
    /// Root angles without a point: family, angle (radians), why.
    missing: Vec<(String, f64, String)>,
}

/// The root angles of `--root-angles-deg` (radians), with the arguments that cannot go
/// together refused.
fn boundary_angles(a: &BoundaryArgs) -> Result<Vec<f64>> {
    // Checked once here, not once per root angle.
    stallfit::aero::check_amplitude_deg("amplitude_deg", a.amplitude_deg)?;
    let angles: Vec<f64> = parse_range(&a.root_angles_deg, "--root-angles-deg")?
        .into_iter()
        .map(|d| stallfit::aero::check_angle_deg("root_angles_deg", d).map(f64::to_radians))
        .collect::<Result<_, _>>()?;
    if a.samples.is_some() && a.continuation {
        bail!("--samples draws the boundary by search; leave out --continuation");
    }
    if a.balance.harmonics > 1 && (a.samples.is_some() || a.continuation) {
        bail!(
            "--harmonics above 1 takes the searched boundary's rows to that order; the band of \
             --samples and the --continuation are the thesis balance's: leave them out"
        );
    }
    Ok(angles)
}

/// Every family's boundary by search at `angles` (matched Mach), taken to `--harmonics`,
/// with the band of `draws` when given.
fn searched_boundary(
    a: &BoundaryArgs,
    wing: &stallfit::structure::Wing,
    fit: &stallfit::aero::FitTable,
    angles: &[f64],
    settings: &stallfit::flutter::branches::BranchSettings,
    draws: Option<&[stallfit::aero::AirfoilModel]>,
) -> Result<SearchedBoundary> {
    let mut out = SearchedBoundary::default();
    let families = a.family.families();
    let bar = super::progress::Progress::new((angles.len() * families.len()) as u64, "root angles");
    let boundaries = stallfit::flutter::matched_mach::flutter_boundaries_matched(
        wing,
        fit,
        angles,
        a.amplitude_deg.to_radians(),
        &families,
        settings,
        &|_, _| bar.tick(),
    );
    for (family, results) in families.into_iter().zip(boundaries) {
        let (found, mut failed) = stallfit::flutter::branches::split_boundary(results);
        let found = rebalanced(a, wing, fit, found, &mut failed)?;
        if let Some(models) = draws {
            let band = stallfit::flutter::branches::boundary_band(
                wing,
                models,
                angles,
                a.amplitude_deg.to_radians(),
                family,
                settings,
            );
            let own = stallfit::flutter::branches::bands_for(&found, &band);
            let others = stallfit::flutter::branches::other_families(&found, &band, &own);
            out.bands.extend(own);
            for (p, note) in found.iter().zip(others) {
                if !note.is_empty() {
                    bar.println(&format!(
                        "root angle {:.2} deg: the band holds the {} family's draws; {note}",
                        p.root_angle_rad.to_degrees(),
                        family.name()
                    ));
                }
                out.notes.push(note);
            }
        }
        out.found_families.push(found);
        for (r, e) in failed {
            bar.println(&format!("root angle {:.2} deg: {e}", r.to_degrees()));
            out.missing
                .push((family.name().to_string(), r, e.to_string()));
        }
    }
    bar.finish();
    Ok(out)
}

fn boundary(a: BoundaryArgs) -> Result<()> {
    let how = if a.continuation {
        POOLED_MACH
    } else {
        "each onset's air loads are those at the Mach number of its speed (matched point)"
    };
    let (wing, fit) = a.model.load(how)?;
    let settings = branch_settings(a.max_speed_mps)?;
    let angles = boundary_angles(&a)?;
    if a.continuation {
        return boundary_by_continuation(&a, &wing, &fit, &angles, &settings);
    }
    // The draws first: a fit with no covariance is refused before any work.
    let draws = band_draws(&fit, a.samples, a.seed)?;
    let searched = searched_boundary(&a, &wing, &fit, &angles, &settings, draws.as_deref())?;
    let found_families = &searched.found_families;
    if found_families.iter().all(Vec::is_empty) {
        eprintln!("no root angle has a boundary point: each row says why");
    }
    let method = a.stability_method()?;
    let stabilities: Vec<BranchStability> = found_families
        .iter()
        .map(|p| matched_stability_of(&wing, &fit, p, a.no_stability, method))
        .collect();
    let rows: Vec<_> = found_families
        .iter()
        .zip(&stabilities)
        .map(|(p, s)| (p.as_slice(), s))
        .collect();
    let solutions: Vec<SolutionConditions> = found_families
        .iter()
        .flatten()
        .map(|p| (&p.cycle.point).into())
        .collect();
    for n in stallfit::flutter::outside_fitted_range(&fit, &wing, "flutter boundary", &solutions) {
        eprintln!("{n}");
    }
    let table = if draws.is_some() {
        report::tables::boundary_table_with_bands(&rows, &searched.bands)
    } else {
        report::tables::boundary_table(&rows)
    };
    emit(
        &report::tables::with_missing_angles(table, &searched.notes, &searched.missing),
        &a.output,
        &a.model.paths(),
    )
}

/// Arguments of `stallfit flutter statics`.
#[derive(Args)]
pub struct StaticsArgs {
    #[command(flatten)]
    pub model: WingAndFit,
    /// Root angle of attack, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub root_angle_deg: f64,
    /// Speeds A:B:STEP in m/s.
    #[arg(long, default_value = "1:30:0.5")]
    pub speeds_mps: String,
    #[command(flatten)]
    pub output: Output,
}

fn statics(a: StaticsArgs) -> Result<()> {
    let (wing, fit) = a
        .model
        .load("each speed's air loads are those at its Mach number")?;
    let speeds = parse_range(&a.speeds_mps, "--speeds-mps")?;
    // The path as far as it goes, and where it ends, if below the last speed asked for.
    let (points, end) = stallfit::flutter::matched_mach::static_path_matched(
        &wing,
        &fit,
        a.root_angle_deg.to_radians(),
        &speeds,
    )?;
    if let Some(end) = end {
        if points.is_empty() {
            return Err(end.into());
        }
        eprintln!("{end}: the table stops there");
    }
    let solutions: Vec<SolutionConditions> = points
        .iter()
        .map(|p| SolutionConditions::steady(p.speed_mps, p.mean_angle_deg))
        .collect();
    for n in stallfit::flutter::outside_fitted_range(&fit, &wing, "static path", &solutions) {
        eprintln!("{n}");
    }
    emit(
        &report::tables::statics_table(&points),
        &a.output,
        &a.model.paths(),
    )
}

/// Arguments of `stallfit flutter linear`.
#[derive(Args)]
pub struct LinearArgs {
    /// Wing file (TOML); the thesis wing of Table 4 when omitted.
    #[arg(long)]
    pub wing: Option<std::path::PathBuf>,
    /// Fit file whose linear air loads (lift slope, apparent-mass coefficients, single-lag
    /// constants) the rows use; the published Table 5 set (thin-airfoil values of Table 2)
    /// when omitted.
    #[arg(long)]
    pub fit: Option<std::path::PathBuf>,
    /// Theodorsen function of the U-g rows (the Padé row is single-lag by construction).
    #[arg(long, value_enum, default_value = "single-lag")]
    pub theodorsen: Theodorsen,
    /// Highest speed searched, m/s.
    #[arg(long, allow_negative_numbers = true, default_value_t = 60.0)]
    pub max_speed_mps: f64,
    #[command(flatten)]
    pub output: Output,
}

fn linear(a: LinearArgs) -> Result<()> {
    let wing = load_wing(a.wing.as_deref())?;
    let settings = stallfit::flutter::LinearSettings {
        max_speed_mps: a.max_speed_mps,
        ..Default::default()
    };
    let fit = load_fit(a.fit.as_deref())?;
    note_mach_nodes(
        &fit,
        "each row is solved at the Mach number of its own flutter speed (matched point)",
    );
    let asked = a.theodorsen.model();
    let theodorsen = |aero: &stallfit::aero::AirfoilModel| match asked {
        TheodorsenModel::SingleLag { .. } => TheodorsenModel::SingleLag {
            lambda1: aero.lift.linear.lambda1,
            lambda2: aero.lift.linear.lambda2,
        },
        exact => exact,
    };
    let rows = stallfit::flutter::matched_mach::linear_flutter_table_matched(
        &wing,
        &fit,
        &theodorsen,
        &settings,
    )?;
    let solutions: Vec<SolutionConditions> = rows
        .iter()
        .filter(|r| r.flutter.speed_mps.is_finite())
        .map(|r| SolutionConditions::linear(r.flutter.speed_mps, r.flutter.frequency_hz))
        .collect();
    for n in stallfit::flutter::outside_fitted_range(&fit, &wing, "linear flutter", &solutions) {
        eprintln!("{n}");
    }
    emit(
        &report::tables::table1_table(&rows, wing.is_chen1993()),
        &a.output,
        &paths([&a.wing, &a.fit]),
    )
}
