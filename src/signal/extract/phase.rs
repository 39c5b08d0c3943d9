//! Phase histories: cut into cycles of 2π from the first sample.

use super::*;

pub(super) fn phase_history(
    mut reader: LoopReader,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let channels = reader.columns().coefficients.len();
    let mut acc = Accumulator::new(names(&reader), settings.harmonics);
    let mut buf = CycleBuffer::new(channels);
    let mut sample = Sample::default();
    let (mut first, mut last) = (None::<f64>, f64::NEG_INFINITY);
    let mut cycle_index = 0i64;
    let mut dropped = 0usize;
    let close = |buf: &mut CycleBuffer, acc: &mut Accumulator, dropped: &mut usize| -> Result<()> {
        let n = buf.len();
        if n == 0 {
            return Ok(());
        }
        let span = buf.abscissa[n - 1] - buf.abscissa[0];
        let coverage = if n > 1 {
            span * n as f64 / (n - 1) as f64
        } else {
            0.0
        };
        if coverage >= settings.min_cycle_coverage * TAU {
            sort_by_phase(buf);
            let phases = buf.abscissa.clone();
            let r = acc.fit(&path, buf.first_line, &phases, buf, true)?;
            acc.add(r);
        } else {
            *dropped += 1;
        }
        buf.clear();
        Ok(())
    };
    while reader.next_sample(&mut sample)? {
        // Traced phase histories carry tracing noise: a step back of less than a thousandth
        // of a cycle is noise (the cycle is sorted before fitting); more is an error.
        if sample.abscissa < last - PHASE_NOISE {
            return Err(data_error(
                &path,
                sample.line,
                format!(
                    "the phase goes backwards ({:.4} deg after {:.4} deg)",
                    sample.abscissa.to_degrees(),
                    last.to_degrees()
                ),
            ));
        }
        last = last.max(sample.abscissa);
        let start = *first.get_or_insert(sample.abscissa);
        let j = ((sample.abscissa - start) / TAU + 1e-9).floor() as i64;
        if j != cycle_index {
            close(&mut buf, &mut acc, &mut dropped)?;
            cycle_index = j;
        }
        buf.push(&sample);
    }
    close(&mut buf, &mut acc, &mut dropped)?;
    if first.is_none() {
        return Err(data_error(&path, 1, "the file has no data rows".into()));
    }
    if acc.cycles() == 0 {
        return Err(data_error(
            &path,
            sample.line.max(1),
            format!(
                "no whole cycle: the phase spans {:.1} deg",
                (last - first.unwrap_or(last)).to_degrees()
            ),
        ));
    }
    let cycles = acc.cycles();
    let (alpha, coefficients) = acc.finish();
    let (alpha0_rad, alphav_rad) = motion(&path, settings, alpha.as_ref())?;
    Ok(LoopHarmonics {
        path,
        kind: Abscissa::Phase,
        alpha0_rad,
        alphav_rad,
        frequency_hz: None,
        reduced_frequency: None,
        cycles,
        partial_cycles_dropped: dropped,
        coefficients,
        flow: FlowConditions::default(),
    })
}
