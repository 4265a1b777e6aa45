//! The paper's claim on its own scenario: from almost every start in p_d2's singularity cell the switched
//! controller completes the task (approach, F^d at p_d2, tracking), and no start collides. `make sweep`
//! measures it over 10⁴ starts (SWEEP.md); this is the few-hundred-start check that runs in `make test`.

use surfnav::scenario::Scenario;
use surfnav::sweep::{Outcome, SweepOptions, sweep};

#[test]
fn in_cell_starts_complete_and_none_collides() {
    let scenario = Scenario::paper().unwrap();
    let options = SweepOptions {
        n: 200,
        // Not the seed the scenario's settings were chosen on (1).
        seed: 7,
        random_targets: false,
        in_target_cell: true,
        threads: None,
    };
    let report = sweep(&scenario, &options, &|_| {}).unwrap();
    let results = &report.results;
    assert_eq!(results.len(), 200);
    let collided: Vec<String> = results
        .iter()
        .filter(|r| r.collisions > 0)
        .map(|r| r.id.to_string())
        .collect();
    assert!(collided.is_empty(), "starts that collided: {collided:?}");
    let completed = results
        .iter()
        .filter(|r| r.outcome == Outcome::Completed)
        .count();
    let failed: Vec<String> = results
        .iter()
        .filter(|r| r.outcome != Outcome::Completed)
        .map(|r| format!("{} {}", r.id, r.outcome))
        .collect();
    assert!(
        completed as f64 >= 0.95 * results.len() as f64,
        "{completed} of {} completed; failed: {failed:?}",
        results.len()
    );
    // Every completed start tracked within the paper's ε outside the bad regions.
    for r in results.iter().filter(|r| r.outcome == Outcome::Completed) {
        assert!(
            r.tracking_max_error_m <= 0.01,
            "{}: tracking error {} m",
            r.id,
            r.tracking_max_error_m
        );
    }
}
