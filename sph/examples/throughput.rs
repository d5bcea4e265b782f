//! SPH core throughput: `cargo run --release -p poresph-sph --example throughput -- [n] [steps]
//! [solute] [quintic]` times an n³ periodic box (default 40³ = 64 000 particles, 50 steps),
//! Wendland C2 at h = 1.3 Δx (with `quintic`: the quintic spline at h = Δx, the scenes' and
//! image runs' default), on 1 and on 2 threads, and prints particle-steps/s. With `solute` the box
//! carries a passive solute (D_m = 1e-9 m²/s, water's order: the diffusive limit does not bind,
//! so the steps are the same) with a step injected through the x face, every solute stage on.

use poresph_sph::bench::{measure, periodic_box};
use poresph_sph::{Injection, KernelKind, SoluteConfig};

/// CPU seconds (user + system, all threads) of this process so far, from /proc/self/stat
/// (Linux; 0 elsewhere). The machine is shared, so CPU time per particle-step is the
/// load-independent figure; wall-clock throughput is what a user sees.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 =
        f.get(11).and_then(|s| s.parse().ok()).unwrap_or(0.0) + f.get(12).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    ticks / 100.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(40);
    let steps: u64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(50);
    let words: Vec<String> = args.collect();
    let solute = words.iter().any(|a| a == "solute");
    let (kernel, h_over_dx) = if words.iter().any(|a| a == "quintic") {
        (KernelKind::QuinticSpline, 1.0)
    } else {
        (KernelKind::WendlandC2, 1.3)
    };
    let max_threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut base = None;
    for threads in [1, 2].into_iter().filter(|&t| t <= max_threads) {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        let mut cpu0 = 0.0;
        let r = pool.install(|| -> Result<_, poresph_sph::SphError> {
            let mut sim = periodic_box(n, kernel, h_over_dx)?;
            if solute {
                let cfg = SoluteConfig { injection: Some(Injection::Step), ..SoluteConfig::new(1e-9, 1e-3) };
                let l = n as f64 * 1e-5;
                sim.add_solute(cfg, |x| (0.5 + 0.5 * (std::f64::consts::TAU * x[1] / l).sin()).clamp(0.0, 1.0))?;
            }
            cpu0 = cpu_seconds();
            measure(&mut sim, steps)
        })?;
        let cpu = cpu_seconds();
        let speedup = base.map_or(1.0, |b: f64| r.particle_steps_per_second / b);
        base.get_or_insert(r.particle_steps_per_second);
        println!(
            "threads {threads}: {} particles × {} steps in {:.3} s = {:.3e} particle-steps/s ({:.1} neighbours/particle, speed-up {speedup:.2}×)",
            r.particles, r.steps, r.seconds, r.particle_steps_per_second, r.neighbours
        );
        println!(
            "  CPU time {:.2} s (steps only, incl. one warm-up step): {:.2} µs CPU per particle-step",
            cpu - cpu0,
            (cpu - cpu0) / (r.particles as f64 * (r.steps + 1) as f64) * 1e6
        );
    }
    Ok(())
}
