//! OBJ load speed: ashlar's loader (`load_obj_parts`, what the rasterizer calls) against tobj's
//! own `load_obj_buf` (triangulated, single index: the options ashlar used it with), interleaved
//! round by round on one file, so that the ratio holds on a shared, noisy machine.
//!
//! `cargo run --release --example obj_load -- [TRIANGLES] [ROUNDS]` (default 1000000 and 7)
//! writes a grid of TRIANGLES triangles with positions, texture coordinates and normals (as
//! exporters write them: `f a/a/a b/b/b c/c/c`) into the temporary directory once, then loads it.

use std::path::Path;
use std::time::{Duration, Instant};

fn write_grid(path: &Path, triangles: u64) {
    let n = ((triangles / 2) as f64).sqrt().ceil() as u64;
    let mut s = String::with_capacity((n * n * 160) as usize);
    use std::fmt::Write;
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let h = 0.1 * (u * 20.0).sin() * (v * 20.0).cos();
            writeln!(s, "v {:.6} {:.6} {:.6}", u * 2.0 - 1.0, h, v * 2.0 - 1.0).unwrap();
            writeln!(s, "vt {u:.6} {v:.6}").unwrap();
            writeln!(s, "vn 0.000000 1.000000 0.000000").unwrap();
        }
    }
    let row = n + 1;
    for j in 0..n {
        for i in 0..n {
            let a = j * row + i + 1;
            let (b, c, d) = (a + 1, a + row + 1, a + row);
            writeln!(s, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
            writeln!(s, "f {a}/{a}/{a} {c}/{c}/{c} {d}/{d}/{d}").unwrap();
        }
    }
    std::fs::write(path, s).unwrap();
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let triangles: u64 = args.get(1).map_or(1_000_000, |a| a.parse().expect("TRIANGLES"));
    let rounds: usize = args.get(2).map_or(7, |a| a.parse().expect("ROUNDS"));
    let dir = std::env::temp_dir().join(format!("ashlar-obj-load-{triangles}"));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("grid.obj");
    if !path.exists() {
        write_grid(&path, triangles);
    }
    let bytes = std::fs::metadata(&path).unwrap().len();
    let source = ashlar::assets::Source::Dir(dir.clone());
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for round in 0..rounds {
        let start = Instant::now();
        let file = ashlar::geometry::obj::load_obj_parts(&source, "grid.obj", true).expect("ashlar loads it");
        let t_ours = start.elapsed();
        let count: usize = file.parts.iter().map(|(_, p)| p.triangle_count()).sum();
        drop(file);

        let start = Instant::now();
        let data = std::fs::read(&path).unwrap();
        let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _) =
            tobj::load_obj_buf(&mut std::io::Cursor::new(data), &options, |_| Err(tobj::LoadError::OpenFileFailed))
                .expect("tobj loads it");
        let t_theirs = start.elapsed();
        let tobj_count: usize = models.iter().map(|m| m.mesh.indices.len() / 3).sum();
        drop(models);
        assert_eq!(count, tobj_count, "both read the same triangles");
        println!(
            "round {round}: ashlar {:.3} s, tobj {:.3} s ({count} triangles, {:.1} MB)",
            t_ours.as_secs_f64(),
            t_theirs.as_secs_f64(),
            bytes as f64 / 1e6
        );
        ours.push(t_ours);
        theirs.push(t_theirs);
    }
    let (a, b) = (median(ours), median(theirs));
    println!(
        "median: ashlar {:.3} s, tobj {:.3} s, ashlar / tobj = {:.2}",
        a.as_secs_f64(),
        b.as_secs_f64(),
        a.as_secs_f64() / b.as_secs_f64()
    );
}
