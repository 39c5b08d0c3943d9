//! Traced loops: the phase recovered from α on the up- and downstroke.

use super::*;

pub(super) fn traced_loop(
    mut reader: LoopReader,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let channels = reader.columns().coefficients.len();
    let mut buf = CycleBuffer::new(channels);
    let mut sample = Sample::default();
    while reader.next_sample(&mut sample)? {
        buf.push(&sample);
    }
    let n = buf.len();
    let needed = 2 + 2 * settings.harmonics;
    if n < needed {
        return Err(data_error(
            &path,
            sample.line.max(1),
            format!(
                "the traced loop has {n} points; {needed} are needed for {} harmonics",
                settings.harmonics
            ),
        ));
    }
    let (imin, amin) =
        buf.alpha
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |m, (i, a)| if a < m.1 { (i, a) } else { m },
            );
    let (imax, amax) =
        buf.alpha
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |m, (i, a)| if a > m.1 { (i, a) } else { m },
            );
    if amax - amin < 1e-9 {
        return Err(data_error(
            &path,
            sample.line.max(1),
            "alpha is constant: a traced loop needs the pitch motion".into(),
        ));
    }
    let measured = (0.5 * (amax + amin), 0.5 * (amax - amin));
    check_motion(&path, (settings.alpha0_rad, settings.alphav_rad), measured)?;
    let alpha0 = settings.alpha0_rad.unwrap_or(measured.0);
    let alphav = settings.alphav_rad.unwrap_or(measured.1);
    check_closed(&path, &buf, amax - amin, sample.line.max(1))?;
    let mut sorted = by_phase(&buf, (imin, imax), (alpha0, alphav));
    sorted.first_line = buf.first_line;
    let mut acc = Accumulator::new(names(&reader), settings.harmonics);
    let phases = sorted.abscissa.clone();
    // α is traced, not measured in time: its series is the assumed sine by construction.
    sorted.alpha.iter_mut().for_each(|a| *a = f64::NAN);
    let r = acc.fit(&path, sorted.first_line, &phases, &sorted, false)?;
    acc.add(r);
    let (_, coefficients) = acc.finish();
    Ok(LoopHarmonics {
        path,
        kind: Abscissa::Traced,
        alpha0_rad: Some(alpha0),
        alphav_rad: Some(alphav),
        frequency_hz: None,
        reduced_frequency: None,
        cycles: 1,
        partial_cycles_dropped: 0,
        coefficients,
        flow: FlowConditions::default(),
    })
}

/// A traced loop must close: its last point returns near its first (within 15 % of the alpha
/// range and 25 % of each coefficient's).
fn check_closed(path: &Path, buf: &CycleBuffer, span_alpha: f64, line: u64) -> Result<()> {
    let n = buf.len();
    // The loop must close: its last point returns near its first.
    let gap_alpha = (buf.alpha[n - 1] - buf.alpha[0]).abs() / span_alpha;
    let mut gap_value: f64 = 0.0;
    for v in &buf.values {
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, &x| {
            (m.0.min(x), m.1.max(x))
        });
        if hi > lo {
            gap_value = gap_value.max((v[n - 1] - v[0]).abs() / (hi - lo));
        }
    }
    if gap_alpha > 0.15 || gap_value > 0.25 {
        return Err(data_error(
            path,
            line,
            format!(
                "the traced loop does not close: its last point is {:.0} % of the alpha range and {:.0} % of the coefficient range from its first",
                100.0 * gap_alpha,
                100.0 * gap_value
            ),
        ));
    }
    Ok(())
}

/// The traced points ordered by the pitch phase recovered from α (`asin` on the upstroke,
/// from the minimum forward to the maximum, cyclically; `π - asin` on the downstroke), in
/// `[-π/2, 3π/2)`, the data carried along; `extremes`: the indices of α's minimum and
/// maximum; `motion`: α0 and αv.
fn by_phase(buf: &CycleBuffer, extremes: (usize, usize), motion: (f64, f64)) -> CycleBuffer {
    let (n, channels) = (buf.len(), buf.values.len());
    let ((imin, imax), (alpha0, alphav)) = (extremes, motion);
    let rising = |i: usize| -> bool {
        let from_min = (i + n - imin) % n;
        let max_from_min = (imax + n - imin) % n;
        from_min <= max_from_min
    };
    let mut phases: Vec<f64> = (0..n)
        .map(|i| {
            let d = ((buf.alpha[i] - alpha0) / alphav).clamp(-1.0, 1.0);
            let p = d.asin();
            if rising(i) {
                p
            } else {
                PI - p
            }
        })
        .collect();
    // Order by phase in [-π/2, 3π/2), carrying the data along.
    let mut order: Vec<usize> = (0..n).collect();
    for p in &mut phases {
        if *p < -FRAC_PI_2 {
            *p += TAU;
        }
    }
    order.sort_by(|&a, &b| phases[a].total_cmp(&phases[b]));
    let mut sorted = CycleBuffer::new(channels);
    for &i in &order {
        sorted.abscissa.push(phases[i]);
        sorted.alpha.push(buf.alpha[i]);
        for (dst, src) in sorted.values.iter_mut().zip(&buf.values) {
            dst.push(src[i]);
        }
    }
    sorted
}
