//! Turning logged samples into what a figure draws: finite, decimated polylines and the ranges of the
//! axes.

use std::ops::Range;

/// How many points a time series keeps at most for drawing. A figure is about 1,000 pixels wide, so
/// this is several points per pixel column: the picture does not change, the files stay small.
pub(super) const MAX_POINTS: usize = 4_000;

/// The largest magnitude a figure draws. Beyond it a value is garbage (a diverged run) that would squash
/// every other sample into one pixel row, and an axis spanning it, or an infinite one, is more than
/// plotters' tick computation can take (it never ends): such values are left out like non-finite ones.
const LIMIT: f64 = 1e12;

/// Whether a figure draws `v`: finite and within [`LIMIT`].
pub(super) fn drawable(v: f64) -> bool {
    v.abs() <= LIMIT
}

/// A polyline broken where the samples stop being finite: each inner vector is drawn as one line.
pub(super) type Segments = Vec<Vec<(f64, f64)>>;

/// The runs of consecutive drawable points of `points`, decimated together to about `max_points`.
///
/// Decimation keeps, of each bucket of consecutive points, the lowest and the highest (in their order),
/// and the first and last point of each run: a spike of one sample still shows, and a line neither
/// starts late nor ends early.
pub(super) fn decimate(
    points: impl IntoIterator<Item = (f64, f64)>,
    max_points: usize,
) -> Segments {
    let runs = finite_runs(points);
    let total: usize = runs.iter().map(Vec::len).sum();
    // Two points per bucket.
    let bucket = total.div_ceil((max_points / 2).max(1)).max(1);
    if bucket <= 2 {
        return runs;
    }
    runs.into_iter()
        .map(|run| decimate_run(&run, bucket))
        .collect()
}

fn finite_runs(points: impl IntoIterator<Item = (f64, f64)>) -> Segments {
    let mut runs: Segments = Vec::new();
    let mut current = Vec::new();
    for (x, y) in points {
        if drawable(x) && drawable(y) {
            current.push((x, y));
        } else if !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

fn decimate_run(run: &[(f64, f64)], bucket: usize) -> Vec<(f64, f64)> {
    let mut kept = Vec::with_capacity(2 * run.len() / bucket + 4);
    for chunk in run.chunks(bucket) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (first, second) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        kept.push(chunk[first]);
        if second != first {
            kept.push(chunk[second]);
        }
    }
    // The ends of the run, so that the line spans it exactly.
    if kept.first() != run.first() {
        kept.insert(0, run[0]);
    }
    if kept.last() != run.last() {
        kept.push(run[run.len() - 1]);
    }
    kept
}

/// The smallest range containing every drawable value, widened by `pad` (a fraction of its span) on each
/// side. A single value, or none, gets a range around it (around 0) so that the axis still has a scale.
pub(super) fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .filter(|&v| drawable(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return -1.0..1.0;
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return lo - half..hi + half;
    }
    lo - pad * span..hi + pad * span
}

/// The (start, end) of each maximal run of consecutive samples for which `flag` holds, in time. A sample
/// stands for its control period, so a run from sample i to sample j spans t_i to t_{j+1}, and a run that
/// reaches the last sample ends one period (the last step) after it: a mode entered at the last record
/// still shows.
pub(super) fn intervals(times: &[f64], flag: impl Fn(usize) -> bool) -> Vec<(f64, f64)> {
    let mut spans = Vec::new();
    let mut start = None;
    for (i, &t) in times.iter().enumerate() {
        match (flag(i), start) {
            (true, None) => start = Some(t),
            (false, Some(t0)) => {
                spans.push((t0, t));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(t0), Some(&t1)) = (start, times.last()) {
        let step = match times {
            [.., a, b] if b > a => b - a,
            _ => 0.0,
        };
        spans.push((t0, t1 + step));
    }
    spans.retain(|&(a, b)| drawable(a) && drawable(b));
    spans
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes_and_ends() {
        let points: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                (
                    f64::from(i),
                    if i == 5_003 {
                        100.0
                    } else {
                        (f64::from(i) * 0.01).sin()
                    },
                )
            })
            .collect();
        let segments = decimate(points, 1_000);
        assert_eq!(segments.len(), 1);
        let kept = &segments[0];
        assert!(kept.len() <= 1_010, "{} points", kept.len());
        assert!(kept.contains(&(5_003.0, 100.0)));
        assert_eq!(kept.first(), Some(&(0.0, 0.0)));
        assert_eq!(kept.last().map(|p| p.0), Some(9_999.0));
        assert!(
            kept.windows(2).all(|w| w[0].0 < w[1].0),
            "kept in time order"
        );
    }

    #[test]
    fn non_finite_samples_break_the_line() {
        let points = [
            (0.0, 1.0),
            (1.0, f64::NAN),
            (2.0, 2.0),
            (3.0, 3.0),
            (f64::INFINITY, 1.0),
        ];
        assert_eq!(
            decimate(points, 100),
            vec![vec![(0.0, 1.0)], vec![(2.0, 2.0), (3.0, 3.0)]]
        );
    }

    #[test]
    fn ranges_of_degenerate_data_still_have_a_scale() {
        assert_eq!(padded_range([], 0.05), -1.0..1.0);
        assert_eq!(padded_range([f64::NAN], 0.05), -1.0..1.0);
        assert_eq!(padded_range([0.0, 0.0], 0.05), -1.0..1.0);
        assert_eq!(padded_range([5.0], 0.05), 4.5..5.5);
        assert_eq!(
            padded_range([0.0, 10.0, f64::NAN, 1e300, -f64::MAX], 0.1),
            -1.0..11.0
        );
    }

    #[test]
    fn intervals_cover_whole_control_periods() {
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let flags = [false, true, true, false, true];
        assert_eq!(
            intervals(&times, |i| flags[i]),
            vec![(1.0, 3.0), (4.0, 5.0)]
        );
    }
}
