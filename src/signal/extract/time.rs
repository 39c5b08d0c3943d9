//! Time histories: cycles cut at upward crossings of α's mid value, period refined.

use super::*;

pub(super) fn time_history(
    reader: LoopReader,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let path = path.as_path();
    // The record is read again for the second pass (and a single period's fit).
    let template = reader.reopen()?;
    let (mid, band) = alpha_mid_and_band(reader, path)?;
    let cut = cut_and_fit_cycles(template.reopen()?, path, settings, mid, band)?;
    let (buf, crossings, dropped_head) = (&cut.rest, cut.crossings, cut.dropped_head);
    let sample_line = cut.last_line;
    let CycleFitter {
        acc,
        periods,
        period_sum,
        ..
    } = cut.fitter;
    let dropped_tail = !buf.abscissa.is_empty();
    if acc.cycles() == 0 && crossings <= 1 {
        // One phase-averaged cycle, sampled uniformly in time over exactly one period.
        if let Some(h) = single_period(template, path, settings)? {
            return Ok(h);
        }
    }
    if acc.cycles() == 0 {
        return Err(data_error(
            path,
            sample_line.max(1),
            format!("not periodic: alpha crosses its mid value upward {} time(s); a whole cycle needs two", crossings),
        ));
    }
    if periods.1 > 1.05 * periods.0 {
        return Err(data_error(
            path,
            sample_line.max(1),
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

/// Pass 1 over a time history: the mid value of α and a quarter of its range (the band it
/// must dip below to arm the next upward crossing); time must increase.
fn alpha_mid_and_band(mut reader: LoopReader, path: &Path) -> Result<(f64, f64)> {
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
    Ok((0.5 * (amax + amin), 0.25 * (amax - amin)))
}

/// The cycles of pass 2 and what was left over.
struct CutCycles<'a> {
    /// The fitter, with every whole cycle taken.
    fitter: CycleFitter<'a>,
    /// Upward crossings of the mid value.
    crossings: usize,
    /// Whether samples before the first crossing were left out.
    dropped_head: bool,
    /// The samples after the last crossing (a partial cycle).
    rest: CycleBuffer,
    /// The last line read.
    last_line: u64,
}

/// Pass 2 over a time history: cycles between upward crossings of the mid value. Reading a
/// cycle and fitting the one before are independent: from the first whole cycle on, the fits
/// run on a thread of their own, fed in order through a channel of two cycles (the results
/// are those of fitting them in turn; memory stays a few cycles).
fn cut_and_fit_cycles<'a>(
    mut reader: LoopReader,
    path: &'a Path,
    settings: &ExtractionSettings,
    mid: f64,
    band: f64,
) -> Result<CutCycles<'a>> {
    let mut sample = Sample::default();
    let channels = reader.columns().coefficients.len();
    let mut fitter = Some(CycleFitter {
        acc: Accumulator::new(names(&reader), settings.harmonics),
        path,
        harmonics: settings.harmonics,
        periods: (f64::INFINITY, 0.0),
        period_sum: 0.0,
    });
    let mut buf = CycleBuffer::new(channels);
    let mut armed = false;
    let mut prev: Option<(f64, f64)> = None;
    let mut crossings: Vec<f64> = Vec::new();
    let mut dropped_head = false;
    let fitter = std::thread::scope(|scope| -> Result<CycleFitter> {
        type Cycle = (CycleBuffer, f64, f64);
        let mut pipeline: Option<(
            std::sync::mpsc::SyncSender<Cycle>,
            std::thread::ScopedJoinHandle<'_, Result<CycleFitter>>,
        )> = None;
        loop {
            match reader.next_sample(&mut sample) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => {
                    // A cycle that failed to fit lies before the row that failed to read.
                    if let Some((sender, worker)) = pipeline.take() {
                        finish(sender, worker)?;
                    }
                    return Err(e);
                }
            }
            if sample.alpha < mid - band {
                armed = true;
            }
            if armed && sample.alpha >= mid {
                if let Some((t0, a0)) = prev {
                    let tc = t0 + (mid - a0) / (sample.alpha - a0) * (sample.abscissa - t0);
                    if let Some(&start) = crossings.last() {
                        let next = CycleBuffer::with_capacity(channels, buf.len());
                        let cycle = (std::mem::replace(&mut buf, next), start, tc - start);
                        let (sender, _) = pipeline.get_or_insert_with(|| {
                            let (sender, cycles) = std::sync::mpsc::sync_channel::<Cycle>(2);
                            let mut f = fitter.take().expect("the fitter starts once");
                            let worker = scope.spawn(move || {
                                for (b, start, guess) in cycles {
                                    f.take(&b, start, guess)?;
                                }
                                Ok(f)
                            });
                            (sender, worker)
                        });
                        if sender.send(cycle).is_err() {
                            // The fits stopped on an error, which the join below reports.
                            break;
                        }
                    } else {
                        dropped_head = !buf.abscissa.is_empty();
                        buf.clear();
                    }
                    crossings.push(tc);
                }
                armed = false;
            }
            prev = Some((sample.abscissa, sample.alpha));
            buf.push(&sample);
        }
        match pipeline {
            Some((sender, worker)) => finish(sender, worker),
            None => Ok(fitter.take().expect("the fitter has not started")),
        }
    })?;
    Ok(CutCycles {
        fitter,
        crossings: crossings.len(),
        dropped_head,
        rest: buf,
        last_line: sample.line,
    })
}

/// Closes the cycles' channel and waits for their fits (a panic there carries on here).
fn finish<'scope, 'a, T>(
    sender: std::sync::mpsc::SyncSender<T>,
    worker: std::thread::ScopedJoinHandle<'scope, Result<CycleFitter<'a>>>,
) -> Result<CycleFitter<'a>> {
    drop(sender);
    worker
        .join()
        .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
}

/// The fits of a time history's whole cycles, in order: each cycle's period refined, its
/// series fitted and turned so that α is a pure sine, and the running sums taken.
struct CycleFitter<'a> {
    acc: Accumulator,
    path: &'a Path,
    harmonics: usize,
    /// The shortest and longest refined period.
    periods: (f64, f64),
    period_sum: f64,
}

impl CycleFitter<'_> {
    /// Fits the cycle in `buf`, which starts at the crossing `start` and lasts about `guess`.
    fn take(&mut self, buf: &CycleBuffer, start: f64, guess: f64) -> Result<()> {
        let period = refine_period(&buf.abscissa, &buf.alpha, start, guess, self.harmonics);
        self.periods = (self.periods.0.min(period), self.periods.1.max(period));
        self.period_sum += period;
        let phases: Vec<f64> = buf
            .abscissa
            .iter()
            .map(|t| TAU * (t - start) / period)
            .collect();
        let mut r = self
            .acc
            .fit(self.path, buf.first_line, &phases, buf, false)?;
        // Re-reference to α = α0 + αv sin φ: φ_new = φ + ξ.
        if let Some(a) = &r.alpha {
            let xi = a.cos[0].atan2(a.sin[0]);
            r.alpha = Some(a.shifted(-xi));
            for f in &mut r.fits {
                f.series = f.series.shifted(-xi);
            }
        }
        self.acc.add(r);
        Ok(())
    }
}

/// A time history of one period, sampled uniformly: the period is `n Δt` (the record ends
/// one sample before it closes), the cycle angle `2π (t - t0) / T`. `None` when the sampling
/// is not uniform (within 1 % of the step), so that the caller reports the record as not
/// periodic.
fn single_period(
    mut reader: LoopReader,
    path: &Path,
    settings: &ExtractionSettings,
) -> Result<Option<LoopHarmonics>> {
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
    use crate::numeric::small_lu::DenseLu;
    let n = times.len();
    let m = 1 + 2 * harmonics;
    if n <= m + 1 {
        return period0;
    }
    // The least squares by their normal equations, summed in one pass over the samples: the
    // Fourier basis over a whole period is nearly orthogonal (its Gram matrix is close to
    // diag(n, n/2, ...)), so they lose nothing against a QR here, and they cost a pass where
    // a QR of the n × m basis cost ten.
    let mut period = period0;
    let mut basis = vec![0.0; n * m];
    let mut gram = vec![0.0; m * m];
    for _ in 0..8 {
        let phase = |i: usize| TAU * (times[i] - start) / period;
        // The series of α at this period (unit weights): the basis, one `sin_cos` per
        // sample, and its Gram matrix and moments.
        gram.fill(0.0);
        let mut coefficients = vec![0.0; m];
        for (i, row) in basis.chunks_exact_mut(m).enumerate() {
            crate::signal::fourier::basis_row(phase(i), harmonics, row);
            for (j, &bj) in row.iter().enumerate() {
                coefficients[j] += bj * alpha[i];
                for (g, &bk) in gram[j * m..=j * m + j].iter_mut().zip(row.iter()) {
                    *g += bj * bk;
                }
            }
        }
        for j in 0..m {
            for k in 0..j {
                gram[k * m + j] = gram[j * m + k];
            }
        }
        // Refused when the phases do not determine the series (a tiny pivot, as the cycle
        // fits refuse a tiny pivot of R: the Gram matrix's pivots are R's squared).
        let Some(lu) = DenseLu::new(gram.clone(), m) else {
            return period0;
        };
        let (lo, hi) = lu
            .pivots()
            .fold((f64::INFINITY, 0.0f64), |(l, h), d| (l.min(d), h.max(d)));
        if lo.is_nan() || lo <= 1e-14 * hi {
            return period0;
        }
        lu.solve(&mut coefficients);
        // The Gauss-Newton step in the period with the series free beside it: the column
        // d(series)/dT = Σ h (s_h cos hφ - c_h sin hφ) (-φ/T) eliminated against the basis,
        // δT = (dᵀr - zᵀBᵀr) / (dᵀd - zᵀBᵀd) with G z = Bᵀd.
        let (mut b_d, mut b_r) = (vec![0.0; m], vec![0.0; m]);
        let (mut d_d, mut d_r) = (0.0, 0.0);
        for (i, row) in basis.chunks_exact(m).enumerate() {
            let mut value = coefficients[0];
            let mut d = 0.0;
            for k in 0..harmonics {
                let (sin_h, cos_h) = (row[1 + 2 * k], row[2 + 2 * k]);
                let (s, c) = (coefficients[1 + 2 * k], coefficients[2 + 2 * k]);
                value += s * sin_h + c * cos_h;
                d += (k + 1) as f64 * (s * cos_h - c * sin_h);
            }
            let d = -d * phase(i) / period;
            let r = alpha[i] - value;
            for (j, &bj) in row.iter().enumerate() {
                b_d[j] += bj * d;
                b_r[j] += bj * r;
            }
            d_d += d * d;
            d_r += d * r;
        }
        let mut z = b_d.clone();
        lu.solve(&mut z);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let dt = (d_r - dot(&z, &b_r)) / (d_d - dot(&z, &b_d));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_period_is_refined_from_a_one_percent_start_on_uneven_samples() {
        // Oracle: the period the samples were made with. α has a second harmonic and a phase
        // offset, the samples are unevenly spaced, and the cycle starts where the crossing
        // estimate would put it (not at the series' zero phase).
        let period = 0.37;
        let alpha = |t: f64| {
            let p = TAU * t / period + 0.3;
            0.1 + 0.15 * p.sin() + 0.02 * (2.0 * p).cos()
        };
        let start = 0.011;
        let times: Vec<f64> = (0..400)
            .map(|i| start + period * (i as f64 + 0.4 * (i as f64 * 1.7).sin()) / 400.0)
            .collect();
        let values: Vec<f64> = times.iter().map(|&t| alpha(t)).collect();
        for guess in [0.99 * period, 1.01 * period] {
            let refined = refine_period(&times, &values, start, guess, 2);
            assert!(
                (refined - period).abs() < 1e-10 * period,
                "{guess} -> {refined}"
            );
        }
        // Too few samples for the series: the start is returned as it came.
        assert_eq!(
            refine_period(&times[..5], &values[..5], start, 0.3, 2).to_bits(),
            0.3f64.to_bits()
        );
    }
}
