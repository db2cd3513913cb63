//! The GPU backend against the CPU reference (runs on lavapipe in CI).

use cabledamp::sweep::gpu::GpuBackend;
use cabledamp::sweep::{
    AxisSpec, CpuBackend, FieldPoint, Grid, Objective, Precision, Sampling, Silent, SweepDevice,
    SweepJob, run_sweep,
};

/// A GPU backend, or `None` (with a note) where no adapter exists and a GPU is not required.
/// With `CI` or `CABLEDAMP_REQUIRE_GPU` set, a missing adapter fails the test.
pub fn gpu(precision: Precision) -> Option<GpuBackend> {
    match GpuBackend::new(precision) {
        Ok(b) => Some(b),
        Err(e) => {
            let required = std::env::var_os("CI").is_some()
                || std::env::var_os("CABLEDAMP_REQUIRE_GPU").is_some();
            if required {
                panic!("a GPU adapter is required (CI is set) but none is usable: {e}");
            }
            eprintln!("SKIPPED: no usable GPU adapter ({e})");
            None
        }
    }
}

fn field_of(
    job: &SweepJob,
    backend: &mut dyn cabledamp::sweep::SweepBackend,
) -> (Vec<FieldPoint>, cabledamp::sweep::SweepReport) {
    let mut rows = Vec::new();
    let mut sink = |_: u64, part: &[FieldPoint]| {
        rows.extend_from_slice(part);
        Ok(())
    };
    let report = run_sweep(job, backend, Some(&mut sink), &Silent).unwrap();
    (rows, report)
}

#[test]
fn scratch_gpu_small() {
    let Some(mut g) = gpu(Precision::F32) else {
        return;
    };
    let grid = Grid::new(
        SweepDevice::Tmd,
        [
            AxisSpec::parse("0").unwrap(),
            AxisSpec::parse("0.1:0.5:5").unwrap(),
            AxisSpec::parse("0.02").unwrap(),
            AxisSpec::parse("0.9:1.1:9").unwrap(),
            AxisSpec::parse("log:0.02:0.5:12").unwrap(),
        ],
    );
    let job = SweepJob::new(
        grid.clone(),
        Sampling::Grid,
        grid.points(),
        3,
        Objective::MinDamping { modes: vec![0, 1] },
        5,
    );
    let (gf, gr) = field_of(&job, &mut g);
    let (cf, cr) = field_of(&job, &mut CpuBackend::new(Precision::F64));
    eprintln!(
        "gpu {:?} failed {} top {:?}",
        gr.info,
        gr.failed,
        gr.top
            .iter()
            .map(|t| (t.index, t.backend_objective))
            .collect::<Vec<_>>()
    );
    eprintln!(
        "cpu failed {} top {:?}",
        cr.failed,
        cr.top
            .iter()
            .map(|t| (t.index, t.backend_objective))
            .collect::<Vec<_>>()
    );
    for i in [0usize, 1, 50, 100, 539] {
        eprintln!(
            "{i}: gpu {:?} {} {:?}\n     cpu {:?} {} {:?}",
            gf[i].objective,
            gf[i].status,
            &gf[i].zeta[..4],
            cf[i].objective,
            cf[i].status,
            &cf[i].zeta[..4]
        );
    }
}

#[test]
fn scratch_gpu_speed() {
    let Some(mut g) = gpu(Precision::F32) else {
        return;
    };
    for (l, sampling) in [
        ("0", Sampling::Grid),
        ("0", Sampling::Random { seed: 1 }),
        ("1.0", Sampling::Grid),
        ("1.0", Sampling::Random { seed: 1 }),
    ] {
        let grid = Grid::new(
            SweepDevice::Tmd,
            [
                AxisSpec::parse(l).unwrap(),
                AxisSpec::parse("0.02:0.5:49").unwrap(),
                AxisSpec::parse("0.005:0.1:20").unwrap(),
                AxisSpec::parse("0.8:1.2:41").unwrap(),
                AxisSpec::parse("log:0.01:1:30").unwrap(),
            ],
        );
        let job = SweepJob::new(
            grid.clone(),
            sampling,
            1_205_400,
            5,
            Objective::MinDamping { modes: vec![0, 1] },
            16,
        );
        let _ = run_sweep(&job, &mut g, None, &Silent).unwrap();
        let gr = run_sweep(&job, &mut g, None, &Silent).unwrap();
        let cr = if std::env::var_os("NOCPU").is_some() {
            gr.clone()
        } else {
            run_sweep(&job, &mut CpuBackend::new(Precision::F64), None, &Silent).unwrap()
        };
        eprintln!(
            "{l} {sampling:?}: gpu {:.3e}/s cpu {:.3e}/s ratio {:.2} failed {} {}; top same {}",
            gr.points as f64 / gr.seconds,
            cr.points as f64 / cr.seconds,
            cr.seconds / gr.seconds,
            gr.failed,
            cr.failed,
            gr.top.iter().map(|t| t.index).collect::<Vec<_>>()
                == cr.top.iter().map(|t| t.index).collect::<Vec<_>>()
        );
    }
}
