//! One cycle: a cycle-angle column (a Glasgow run's phase-averaged cycle), or a time history
//! that spans exactly one period. The harmonics are fitted by least squares in the file's own
//! angle and turned to the pitch phase that α's first harmonic measures.

use super::*;

/// Largest rms of α about its own first harmonic, as a share of the amplitude, for a record
/// to count as one sinusoidal pitch cycle. The 72 good runs of the shared Glasgow data lie at
/// 0.8-2.6 %; the corrupt run 11013671 at 43 %.
pub const SINGLE_CYCLE_RESIDUAL_SHARE: f64 = 0.10;

/// Reads a cycle-angle file: every row is one sample of the one cycle.
pub(super) fn cycle_angle(
    mut reader: LoopReader,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let mut buf = CycleBuffer::new(reader.columns().coefficients.len());
    let mut sample = Sample::default();
    let mut last = f64::NEG_INFINITY;
    while reader.next_sample(&mut sample)? {
        if sample.abscissa <= last {
            return Err(data_error(
                &path,
                sample.line,
                format!(
                    "the cycle angle does not increase ({:.4} rad after {:.4} rad)",
                    sample.abscissa, last
                ),
            ));
        }
        last = sample.abscissa;
        buf.push(&sample);
    }
    let n = buf.len();
    if n == 0 {
        return Err(data_error(&path, 1, "the file has no data rows".into()));
    }
    let span = buf.abscissa[n - 1] - buf.abscissa[0];
    if span >= TAU {
        return Err(data_error(
            &path,
            sample.line,
            format!(
                "the cycle angle spans {:.1} deg: a cycle-angle file holds one cycle (less than 360 deg)",
                span.to_degrees()
            ),
        ));
    }
    let phases = buf.abscissa.clone();
    let mut h = one_cycle(
        &path,
        &names(&reader),
        &phases,
        &buf,
        settings,
        Abscissa::CycleAngle,
    )?;
    if let Some(run) = reader.run_info() {
        h.frequency_hz = Some(run.frequency_hz);
        h.reduced_frequency = Some(run.reduced_frequency);
        h.flow = FlowConditions {
            mach: Some(run.mach),
            reynolds: Some(run.reynolds),
            speed_mps: Some(run.speed_mps),
        };
    }
    Ok(h)
}

/// The harmonics of one cycle sampled at `angles` (radians, increasing, within one cycle,
/// zero anywhere): unweighted least squares in the angles, then every series turned so that
/// `α = α0 + αv sin φ`. Refuses a record whose α is not one sinusoid
/// ([`SINGLE_CYCLE_RESIDUAL_SHARE`]). The cycle-to-cycle scatter is unknown: the standard
/// errors are left empty.
pub(super) fn one_cycle(
    path: &Path,
    names: &[String],
    angles: &[f64],
    buf: &CycleBuffer,
    settings: &ExtractionSettings,
    kind: Abscissa,
) -> Result<LoopHarmonics> {
    let h = settings.harmonics;
    let n = angles.len();
    if n <= 1 + 2 * h {
        return Err(data_error(
            path,
            buf.first_line,
            format!(
                "the cycle has {n} points, too few for {} Fourier coefficients",
                1 + 2 * h
            ),
        ));
    }
    let coverage = (angles[n - 1] - angles[0]) * n as f64 / (n - 1) as f64;
    if coverage < settings.min_cycle_coverage * TAU {
        return Err(data_error(
            path,
            buf.first_line,
            format!(
                "the record covers {:.1} deg of the cycle; at least {:.0} % of a cycle is needed",
                coverage.to_degrees(),
                100.0 * settings.min_cycle_coverage
            ),
        ));
    }
    let ones = vec![1.0; n];
    let design = |harmonics: usize| {
        CycleDesign::new(angles, &ones, harmonics).ok_or_else(|| {
            data_error(
                path,
                buf.first_line,
                "the cycle's angles do not determine the harmonics (too few distinct angles)"
                    .into(),
            )
        })
    };
    check_one_sinusoid(path, buf, &design(1)?)?;
    let design = design(h)?;
    let alpha = design.fit(&buf.alpha).series;
    // Re-reference to α = α0 + αv sin φ: φ = θ + ξ.
    let xi = alpha.cos[0].atan2(alpha.sin[0]);
    let alpha = alpha.shifted(-xi);
    let coefficients = names
        .iter()
        .zip(&buf.values)
        .map(|(name, values)| {
            let fit = design.fit(values);
            CoefficientHarmonics {
                name: name.clone(),
                series: fit.series.shifted(-xi),
                standard_error: Vec::new(),
                rms_residual: fit.rms_residual,
                range: {
                    let (lo, hi) = extremes(values);
                    hi - lo
                },
            }
        })
        .collect();
    let (alpha0_rad, alphav_rad) = motion(path, settings, Some(&alpha))?;
    Ok(LoopHarmonics {
        path: path.to_path_buf(),
        kind,
        alpha0_rad,
        alphav_rad,
        frequency_hz: None,
        reduced_frequency: None,
        cycles: 1,
        partial_cycles_dropped: 0,
        coefficients,
        flow: FlowConditions::default(),
    })
}

/// α must be one sinusoid: its rms about its own first harmonic (`first`: the one-harmonic
/// design), against its amplitude, at most [`SINGLE_CYCLE_RESIDUAL_SHARE`].
fn check_one_sinusoid(path: &Path, buf: &CycleBuffer, first: &CycleDesign) -> Result<()> {
    let first = first.fit(&buf.alpha);
    let amplitude = first.series.sin[0].hypot(first.series.cos[0]);
    if amplitude.is_nan() || amplitude <= 0.0 {
        return Err(data_error(
            path,
            buf.first_line,
            "alpha does not oscillate: there is no pitch motion to reference the phase to".into(),
        ));
    }
    let share = first.rms_residual / amplitude;
    if share > SINGLE_CYCLE_RESIDUAL_SHARE {
        return Err(data_error(
            path,
            buf.first_line,
            format!(
                "the incidence is not one sinusoidal cycle: its rms about its first harmonic is {:.3} deg, {:.1} % of its amplitude {:.3} deg (at most {:.0} % is accepted); the record looks corrupt",
                first.rms_residual.to_degrees(),
                100.0 * share,
                amplitude.to_degrees(),
                100.0 * SINGLE_CYCLE_RESIDUAL_SHARE
            ),
        ));
    }
    Ok(())
}
