//! Mismatch windows: from the samples where a bench's baseline misses (its own test of
//! what noise explains) to time spans, merged across short gaps, short ones dropped.

/// Sample ranges [a, b) of the runs of `flagged`; runs closer than `merge_within` [s] are one,
/// and spans shorter than `min_duration` [s] (first to last sample) are dropped.
pub fn spans(time: &[f64], flagged: &[bool], merge_within: f64, min_duration: f64) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = vec![];
    let mut k = 0;
    while k < flagged.len() {
        if !flagged[k] {
            k += 1;
            continue;
        }
        let start = k;
        while k < flagged.len() && flagged[k] {
            k += 1;
        }
        match out.last_mut() {
            Some(last) if time[start] - time[last.1 - 1] < merge_within => last.1 = k,
            _ => out.push((start, k)),
        }
    }
    out.retain(|&(a, b)| time[b - 1] - time[a] >= min_duration);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_close_runs_and_drops_short_ones() {
        let time: Vec<f64> = (0..40).map(|k| k as f64 * 0.01).collect();
        let mut flagged = vec![false; 40];
        for k in (2..6).chain(8..12).chain(30..31) {
            flagged[k] = true;
        }
        assert_eq!(spans(&time, &flagged, 0.035, 0.0), vec![(2, 12), (30, 31)]);
        assert_eq!(spans(&time, &flagged, 0.025, 0.0), vec![(2, 6), (8, 12), (30, 31)]);
        assert_eq!(spans(&time, &flagged, 0.035, 0.05), vec![(2, 12)]);
    }
}
