//! Time histories: cycles cut at upward crossings of α's mid value, period refined.

use super::*;

pub(super) fn time_history(
    mut reader: LoopReader,
    path: &Path,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    // Pass 1: the range of α, and time must increase.
    let mut sample = Sample::default();
    let (mut amin, mut amax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut last_t = f64::NEG_INFINITY;
    let mut count = 0usize;
    while reader.next_motion(&mut sample)? {
        if sample.abscissa <= last_t {
            return Err(data_error(
                path,
                sample.line,
                format!(
                    "time does not increase ({} s after {} s)",
                    sample.abscissa, last_t
                ),
            ));
        }
        last_t = sample.abscissa;
        amin = amin.min(sample.alpha);
        amax = amax.max(sample.alpha);
        count += 1;
    }
    if count == 0 {
        return Err(data_error(path, 1, "the file has no data rows".into()));
    }
    if amax - amin < 1e-9 {
        return Err(data_error(path, sample.line.max(1), format!("alpha is constant ({:.6} deg): there is no pitch oscillation to reference the phase to", amin.to_degrees())));
    }
    let mid = 0.5 * (amax + amin);
    let band = 0.25 * (amax - amin);

    // Pass 2: cycles between upward crossings of the mid value.
    let mut reader = LoopReader::open_as(path, &settings.coefficients, settings.input_format)?;
    let channels = reader.columns().coefficients.len();
    let mut acc = Accumulator::new(names(&reader), settings.harmonics);
    let mut buf = CycleBuffer::new(channels);
    let mut armed = false;
    let mut prev: Option<(f64, f64)> = None;
    let mut crossings: Vec<f64> = Vec::new();
    let mut periods = (f64::INFINITY, 0.0f64);
    let mut period_sum = 0.0;
    let mut dropped_head = false;
    while reader.next_sample(&mut sample)? {
        if sample.alpha < mid - band {
            armed = true;
        }
        if armed && sample.alpha >= mid {
            if let Some((t0, a0)) = prev {
                let tc = t0 + (mid - a0) / (sample.alpha - a0) * (sample.abscissa - t0);
                if let Some(&start) = crossings.last() {
                    let period = refine_period(
                        &buf.abscissa,
                        &buf.alpha,
                        start,
                        tc - start,
                        settings.harmonics,
                    );
                    periods = (periods.0.min(period), periods.1.max(period));
                    period_sum += period;
                    let phases: Vec<f64> = buf
                        .abscissa
                        .iter()
                        .map(|t| TAU * (t - start) / period)
                        .collect();
                    let mut r = acc.fit(path, buf.first_line, &phases, &buf, false)?;
                    // Re-reference to α = α0 + αv sin φ: φ_new = φ + ξ.
                    if let Some(a) = &r.alpha {
                        let xi = a.cos[0].atan2(a.sin[0]);
                        r.alpha = Some(a.shifted(-xi));
                        for f in &mut r.fits {
                            f.series = f.series.shifted(-xi);
                        }
                    }
                    acc.add(r);
                } else {
                    dropped_head = !buf.abscissa.is_empty();
                }
                buf.clear();
                crossings.push(tc);
            }
            armed = false;
        }
        prev = Some((sample.abscissa, sample.alpha));
        buf.push(&sample);
    }
    let dropped_tail = !buf.abscissa.is_empty();
    if acc.cycles() == 0 && crossings.len() <= 1 {
        // One phase-averaged cycle, sampled uniformly in time over exactly one period.
        if let Some(h) = single_period(path, settings)? {
            return Ok(h);
        }
    }
    if acc.cycles() == 0 {
        return Err(data_error(
            path,
            sample.line.max(1),
            format!("not periodic: alpha crosses its mid value upward {} time(s); a whole cycle needs two", crossings.len()),
        ));
    }
    if periods.1 > 1.05 * periods.0 {
        return Err(data_error(
            path,
            sample.line.max(1),
            format!(
                "not periodic: cycle periods range from {:.6} s to {:.6} s",
                periods.0, periods.1
            ),
        ));
    }
    let cycles = acc.cycles();
    let frequency = cycles as f64 / period_sum;
    let k = match (settings.semichord_m, settings.speed_mps) {
        (Some(b), Some(u)) => Some(TAU * frequency * b / u),
        _ => None,
    };
    let (alpha, coefficients) = acc.finish();
    let (alpha0_rad, alphav_rad) = motion(path, settings, alpha.as_ref())?;
    Ok(LoopHarmonics {
        path: path.to_path_buf(),
        kind: Abscissa::Time,
        alpha0_rad,
        alphav_rad,
        frequency_hz: Some(frequency),
        reduced_frequency: k,
        cycles,
        partial_cycles_dropped: dropped_head as usize + dropped_tail as usize,
        coefficients,
        flow: FlowConditions::default(),
    })
}

/// A time history of one period, sampled uniformly: the period is `n Δt` (the record ends
/// one sample before it closes), the cycle angle `2π (t - t0) / T`. `None` when the sampling
/// is not uniform (within 1 % of the step), so that the caller reports the record as not
/// periodic.
fn single_period(path: &Path, settings: &ExtractionSettings) -> Result<Option<LoopHarmonics>> {
    let mut reader = LoopReader::open_as(path, &settings.coefficients, settings.input_format)?;
    let mut buf = CycleBuffer::new(reader.columns().coefficients.len());
    let mut sample = Sample::default();
    while reader.next_sample(&mut sample)? {
        buf.push(&sample);
    }
    let n = buf.len();
    if n < 3 {
        return Ok(None);
    }
    let t = &buf.abscissa;
    let step = (t[n - 1] - t[0]) / (n - 1) as f64;
    if t.windows(2)
        .any(|w| ((w[1] - w[0]) - step).abs() > 0.01 * step)
    {
        return Ok(None);
    }
    let period = step * n as f64;
    let angles: Vec<f64> = t.iter().map(|x| TAU * (x - t[0]) / period).collect();
    let mut h = super::cycle::one_cycle(
        path,
        &names(&reader),
        &angles,
        &buf,
        settings,
        Abscissa::Time,
    )?;
    h.frequency_hz = Some(1.0 / period);
    h.reduced_frequency = match (settings.semichord_m, settings.speed_mps) {
        (Some(b), Some(u)) => Some(TAU * b / (u * period)),
        _ => None,
    };
    Ok(Some(h))
}

/// Refines the period of one cycle of a time history by Gauss-Newton on the fit of α:
/// α(t) ≈ Fourier series in `φ = 2π (t - start) / T`, with the series' coefficients and `T`
/// as unknowns (the crossing times only start it). The phase offset left is removed later by
/// turning the harmonics so that α is a pure sine. Returns `period0` if the fit fails.
pub(super) fn refine_period(
    times: &[f64],
    alpha: &[f64],
    start: f64,
    period0: f64,
    harmonics: usize,
) -> f64 {
    use faer::prelude::*;
    use faer::Mat;
    let n = times.len();
    let m = 1 + 2 * harmonics;
    if n <= m + 1 {
        return period0;
    }
    let mut period = period0;
    let mut basis = Mat::<f64>::zeros(n, m);
    let mut design = Mat::<f64>::zeros(n, m + 1);
    let mut residual = Mat::<f64>::zeros(n, 1);
    let values = Mat::<f64>::from_fn(n, 1, |i, _| alpha[i]);
    let mut row = vec![0.0; m];
    for _ in 0..8 {
        let phase = |i: usize| TAU * (times[i] - start) / period;
        // The Fourier basis at the phases of this period, one `sin_cos` per sample.
        for i in 0..n {
            crate::signal::fourier::basis_row(phase(i), harmonics, &mut row);
            for (j, v) in row.iter().enumerate() {
                basis[(i, j)] = *v;
            }
        }
        // The series of α at this period (least squares, unit weights), refused when the
        // phases do not determine it (a tiny pivot of R, as the cycle fits refuse it).
        let qr = basis.qr();
        let r = qr.R();
        let pivots = (0..m).map(|j| r[(j, j)].abs());
        let (lo, hi) = pivots.fold((f64::INFINITY, 0.0f64), |(l, h), d| (l.min(d), h.max(d)));
        if lo.is_nan() || lo <= 1e-7 * hi {
            return period0;
        }
        let a = qr.solve_lstsq(&values);
        // Columns: the basis, then d(series)/dT = Σ h (s_h cos hφ - c_h sin hφ) (-φ/T).
        for i in 0..n {
            let mut value = a[(0, 0)];
            let mut d = 0.0;
            for k in 0..harmonics {
                let (sin_h, cos_h) = (basis[(i, 1 + 2 * k)], basis[(i, 2 + 2 * k)]);
                let (s, c) = (a[(1 + 2 * k, 0)], a[(2 + 2 * k, 0)]);
                value += s * sin_h + c * cos_h;
                d += (k + 1) as f64 * (s * cos_h - c * sin_h);
            }
            for j in 0..m {
                design[(i, j)] = basis[(i, j)];
            }
            design[(i, m)] = -d * phase(i) / period;
            residual[(i, 0)] = alpha[i] - value;
        }
        let step = design.qr().solve_lstsq(&residual);
        let dt = step[(m, 0)];
        if !dt.is_finite() || dt.abs() > 0.05 * period {
            return period0;
        }
        period += dt;
        if dt.abs() < 1e-14 * period {
            break;
        }
    }
    period
}
