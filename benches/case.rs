//! Per-case cost of the physics core, release build, one thread.
//!
//!     cargo bench --bench case
//!
//! `dynamics_case`: trim + both linear models + eigenvalues + mode identification + levels
//! (target ≤ 2 µs, docs/performance.md). `analyze_case`: the whole chapter-3 + chapter-4 analysis of
//! one case, as `analyze --json` computes it (without printing); `analyze_on_planform`: the
//! same on a kept [`Planform`]; `analyze_into_record`: the same written into a kept record, as
//! the study runner computes every case; `planform`: taking
//! the planform itself. `lateral_point`: one evaluation of the stability-boundary refinement
//! (on a kept planform, the Dutch-roll mode alone, as the refinement does it). `eigen_*`: one
//! 4×4 matrix.

use divan::{Bencher, black_box};
use stabsweep::analysis::{
    Analysis, Condition, Planform, analyze, analyze_into, analyze_on, lateral_on,
};
use stabsweep::dynamic_analysis::{Basis, dynamics, inputs};
use stabsweep::physics::eigen;
use stabsweep::physics::longitudinal::{TrimDerivatives, trim};

fn main() {
    divan::main();
}

fn a300() -> stabsweep::aircraft::Aircraft {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/aircraft/a300.toml"
    ))
    .unwrap();
    stabsweep::aircraft::load_aircraft(&text, "a300.toml", &[]).unwrap()
}

const COND: Condition = Condition {
    speed: 150.0,
    altitude: 3000.0,
};

#[divan::bench]
fn dynamics_case(b: Bencher) {
    let ac = a300();
    let a = analyze(&ac, COND).unwrap();
    let basis = Basis::of(&a);
    let td = TrimDerivatives {
        cl_alpha: a.cl_alpha,
        cm_alpha: a.cm_alpha,
        cm_0: a.cm_0,
        cl_eta: a.cl_eta,
        cm_eta: a.cm_eta,
        cm_q: a.cm_q,
        cl_q: a.cl_q,
    };
    b.bench(|| {
        let t = trim(black_box(&td), black_box(basis.cl));
        let bs = Basis {
            alpha_tr: stabsweep::physics::dynamics::Angle::new(t.alpha),
            ..basis
        };
        dynamics(&inputs(black_box(&ac), &bs))
    });
}

#[divan::bench]
fn analyze_case(b: Bencher) {
    let ac = a300();
    b.bench(|| analyze(black_box(&ac), black_box(COND)));
}

#[divan::bench]
fn analyze_on_planform(b: Bencher) {
    let ac = a300();
    let pf = Planform::of(&ac);
    b.bench(|| analyze_on(black_box(&ac), black_box(&pf), black_box(COND), false));
}

#[divan::bench]
fn analyze_into_record(b: Bencher) {
    let ac = a300();
    let pf = Planform::of(&ac);
    let mut record = Analysis::default();
    let mut memo = stabsweep::memo::Memo::new();
    b.bench_local(|| {
        analyze_into(
            black_box(&ac),
            black_box(&pf),
            black_box(COND),
            false,
            &mut memo,
            &mut record,
        )
        .is_ok()
    });
}

#[divan::bench]
fn planform(b: Bencher) {
    let ac = a300();
    b.bench(|| Planform::of(black_box(&ac)));
}

/// One evaluation of the stability-boundary refinement: the lateral part of the analysis
/// (`lateral_on`) and the Dutch-roll mode, which gives the Dutch-roll criterion.
#[divan::bench]
fn lateral_point(b: Bencher) {
    let ac = a300();
    let pf = Planform::of(&ac);
    b.bench(|| {
        let p = lateral_on(black_box(&ac), black_box(&pf), black_box(COND)).unwrap();
        (p.spiral_criterion, p.dutch_roll())
    });
}

#[divan::bench]
fn eigen_quartic(b: Bencher) {
    let ac = a300();
    let a = analyze(&ac, COND).unwrap();
    let m = a.dynamics.lat.a;
    b.bench(|| eigen::eigenvalues(black_box(&m)));
}

/// Both matrices of a case, one after the other (`eigen_two`) and side by side (`eigen_pair`,
/// as the runner takes them).
#[divan::bench]
fn eigen_two(b: Bencher) {
    let ac = a300();
    let a = analyze(&ac, COND).unwrap();
    let (long, lat) = (a.dynamics.long.a, a.dynamics.lat.a);
    b.bench(|| {
        (
            eigen::eigenvalues(black_box(&long)),
            eigen::eigenvalues(black_box(&lat)),
        )
    });
}

#[divan::bench]
fn eigen_pair(b: Bencher) {
    let ac = a300();
    let a = analyze(&ac, COND).unwrap();
    let (long, lat) = (a.dynamics.long.a, a.dynamics.lat.a);
    b.bench(|| eigen::eigenvalues_pair(black_box(&long), black_box(&lat)));
}

#[divan::bench]
fn eigen_schur(b: Bencher) {
    let ac = a300();
    let a = analyze(&ac, COND).unwrap();
    let m = a.dynamics.lat.a;
    b.bench(|| eigen::schur_eigenvalues(black_box(&m)));
}

/// Collection cost per row alone: 8192 precomputed analyses pushed into Arrow arrays (no
/// Parquet encoding).
#[divan::bench(args = ["default", "all"])]
fn collect_rows(b: Bencher, set: &str) {
    use stabsweep::study::columns::{Rows, arrow_schema, columns};
    let (study, cases, values) = precomputed(set);
    let cols = columns(&study).unwrap();
    let schema = arrow_schema(&cols, Default::default());
    b.counter(divan::counter::ItemsCount::new(8192usize))
        .bench(|| {
            let mut rows = Rows::new(&cols, schema.clone(), 2, None, 8192).unwrap();
            for ((c, a), v) in cases.iter().zip(&values) {
                let refs: Vec<&stabsweep::aircraft::setter::AxisValue> = v.iter().collect();
                rows.push(*c, "ok", None, &refs, Some(a));
            }
            rows.finish().unwrap().num_rows()
        });
}

type Precomputed = (
    stabsweep::study::Study,
    Vec<(u64, stabsweep::analysis::Analysis)>,
    Vec<Vec<stabsweep::aircraft::setter::AxisValue>>,
);

/// 8192 analysed cases of a CG × speed grid, with their axis values.
fn precomputed(set: &str) -> Precomputed {
    use stabsweep::study::runner::evaluate;
    let text = format!(
        "[study]\nname = \"w\"\naircraft = \"a300.toml\"\ncolumns = \"{set}\"\n[[axis]]\npath = \"cg.x_over_mac\"\nlinspace = [0.1, 0.45, 64]\n[[axis]]\npath = \"flight.speed\"\nlinspace = [90.0, 230.0, 128]\n"
    );
    let study = stabsweep::study::Study::parse(&text, "w.toml").unwrap();
    let mut work = a300();
    let mut idx = vec![0; 2];
    let cases: Vec<(u64, stabsweep::analysis::Analysis)> = (0..8192)
        .map(|c| (c, evaluate(&study, &mut work, c, &mut idx).unwrap().0))
        .collect();
    let values = (0..8192u64)
        .map(|c| {
            study.indices(c, &mut idx);
            study
                .axes
                .iter()
                .zip(&idx)
                .map(|(a, &k)| a.values[k].clone())
                .collect()
        })
        .collect();
    (study, cases, values)
}

/// Write-only cost per row (no physics): 8192 precomputed analyses collected into Arrow arrays
/// in the runner's batches and encoded to Parquet (zstd 1, byte-stream-split) in memory.
#[divan::bench(args = ["default", "all"])]
fn write_rows(b: Bencher, set: &str) {
    use stabsweep::study::columns::{Rows, arrow_schema, columns};
    use stabsweep::study::runner::{batch_rows, writer_props};
    let (study, cases, values) = precomputed(set);
    let cols = columns(&study).unwrap();
    let schema = arrow_schema(&cols, Default::default());
    let props = writer_props(&cols, Vec::new(), 8192);
    // Batches as the runner sizes them.
    let per_batch = batch_rows(cols.len());
    b.counter(divan::counter::ItemsCount::new(8192usize))
        .bench(|| {
            let mut w =
                stabsweep::study::runner::part_writer(Vec::new(), schema.clone(), props.clone())
                    .unwrap();
            let mut rows = Rows::new(&cols, schema.clone(), 2, None, per_batch).unwrap();
            for ((c, a), v) in cases.iter().zip(&values) {
                let refs: Vec<&stabsweep::aircraft::setter::AxisValue> = v.iter().collect();
                rows.push(*c, "ok", None, &refs, Some(a));
                if rows.len() >= per_batch {
                    w.write(&rows.finish().unwrap()).unwrap();
                }
            }
            if !rows.is_empty() {
                w.write(&rows.finish().unwrap()).unwrap();
            }
            w.into_inner().unwrap().len()
        });
}
