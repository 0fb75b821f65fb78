//! Sub-pixel sampling patterns: counts, ranges, reproducibility, the Poisson distance, the
//! strata, parsing, the adaptive test, and convergence on an edge-heavy pixel.

use ashlar::sampling::{needs_more, poisson_disc, samples, strata, variance, AaMode, Pattern, Rng, POISSON_RADIUS};

const SIZES: [u32; 12] = [1, 2, 3, 4, 5, 7, 8, 9, 16, 17, 64, 100];

#[test]
fn pcg32_matches_the_reference_sequence() {
    // pcg32-demo (O'Neill's reference implementation) with pcg32_srandom_r(&rng, 42, 54).
    let mut rng = Rng::new(42, 54);
    let got: Vec<u32> = (0..6).map(|_| rng.next_u32()).collect();
    assert_eq!(got, [0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e]);
}

#[test]
fn uniform_floats_are_in_range_and_fair() {
    let mut rng = Rng::new(7, 0);
    let (mut sum32, mut sum64) = (0.0f64, 0.0f64);
    let m = 100_000;
    for _ in 0..m {
        let (a, b) = (rng.next_f32(), rng.next_f64());
        assert!((0.0..1.0).contains(&a) && (0.0..1.0).contains(&b));
        sum32 += a as f64;
        sum64 += b;
    }
    // Mean of m uniforms: standard deviation 1/√(12 m) ≈ 0.0009; allow 5σ.
    assert!((sum32 / m as f64 - 0.5).abs() < 0.0046);
    assert!((sum64 / m as f64 - 0.5).abs() < 0.0046);
}

#[test]
fn every_pattern_gives_its_count_in_the_unit_square() {
    let mut rng = Rng::new(1, 2);
    for pattern in Pattern::ALL {
        for n in SIZES {
            let s = samples(pattern, n, &mut rng);
            let want = if pattern == Pattern::Centre { 1 } else { n as usize };
            assert_eq!(s.len(), want, "{pattern} n={n}");
            assert_eq!(s.len(), pattern.count(n));
            for p in &s {
                assert!(p.iter().all(|c| (0.0..1.0).contains(c)), "{pattern} n={n}: {p:?} outside [0,1)²");
            }
        }
    }
    assert_eq!(samples(Pattern::Centre, 16, &mut rng), vec![[0.5, 0.5]]);
}

#[test]
fn a_seed_reproduces_its_samples() {
    for pattern in Pattern::ALL {
        let a = samples(pattern, 16, &mut Rng::new(99, 5));
        let b = samples(pattern, 16, &mut Rng::new(99, 5));
        assert_eq!(a, b, "{pattern}");
        let c = samples(pattern, 16, &mut Rng::new(100, 5));
        let d = samples(pattern, 16, &mut Rng::new(99, 6));
        let random = !matches!(pattern, Pattern::Centre | Pattern::Grid);
        assert_eq!(a != c, random, "{pattern}: another seed");
        assert_eq!(a != d, random, "{pattern}: another stream");
    }
}

#[test]
fn grid_is_the_square_grid_of_cell_centres() {
    let g = samples(Pattern::Grid, 16, &mut Rng::new(0, 0));
    let mut want = Vec::new();
    for row in 0..4 {
        for col in 0..4 {
            want.push([(col as f32 + 0.5) / 4.0, (row as f32 + 0.5) / 4.0]);
        }
    }
    assert_eq!(g, want);
}

#[test]
fn strata_tile_the_pixel_with_equal_areas() {
    let mut rng = Rng::new(3, 3);
    for n in SIZES {
        let cells = strata(n);
        assert_eq!(cells.len(), n as usize);
        for c in &cells {
            let area = (c.x1 - c.x0) as f64 * (c.y1 - c.y0) as f64;
            assert!((area - 1.0 / n as f64).abs() < 1e-6, "n={n} area {area}");
        }
        for _ in 0..2000 {
            let p = [rng.next_f32(), rng.next_f32()];
            assert_eq!(cells.iter().filter(|c| c.contains(p)).count(), 1, "n={n} {p:?}");
        }
    }
}

#[test]
fn jittered_has_exactly_one_sample_per_stratum() {
    let mut rng = Rng::new(11, 0);
    for n in SIZES {
        for _ in 0..50 {
            let s = samples(Pattern::Jittered, n, &mut rng);
            for c in strata(n) {
                assert_eq!(s.iter().filter(|&&p| c.contains(p)).count(), 1, "n={n}");
            }
        }
    }
}

#[test]
fn poisson_keeps_its_minimum_distance_and_exact_count() {
    let mut rng = Rng::new(5, 1);
    println!("poisson: n, patterns, relaxed, mean d/d0, min d/d0, mean d·√n, mean nearest·√n");
    for n in [4u32, 16, 64, 256] {
        let runs = if n == 256 { 20 } else { 200 };
        let (mut relaxed, mut ratio_sum, mut ratio_min, mut nearest_sum) = (0, 0.0, 1.0f32, 0.0);
        for _ in 0..runs {
            let pd = poisson_disc(n, &mut rng);
            assert_eq!(pd.points.len(), n as usize);
            assert!((pd.initial_distance - POISSON_RADIUS / (n as f32).sqrt()).abs() < 1e-7);
            let mut nearest = f32::INFINITY;
            for (i, p) in pd.points.iter().enumerate() {
                assert!(p.iter().all(|c| (0.0..1.0).contains(c)));
                for q in &pd.points[i + 1..] {
                    let dist = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
                    nearest = nearest.min(dist);
                    assert!(dist >= pd.min_distance * (1.0 - 1e-6), "n={n}: {dist}");
                }
            }
            let ratio = pd.min_distance / pd.initial_distance;
            relaxed += (ratio < 1.0) as u32;
            ratio_sum += ratio;
            ratio_min = ratio_min.min(ratio);
            nearest_sum += nearest * (n as f32).sqrt();
        }
        println!(
            "poisson: {n:4} {runs:4} {relaxed:4} {:.3} {:.3} {:.3} {:.3}",
            ratio_sum / runs as f32,
            ratio_min,
            ratio_sum / runs as f32 * POISSON_RADIUS,
            nearest_sum / runs as f32
        );
        // The distance is rarely relaxed far below the target: on average within 10%.
        assert!(ratio_sum / runs as f32 > 0.9, "n={n}");
    }
}

#[test]
fn names_parse_and_errors_say_what_is_expected() {
    for p in Pattern::ALL {
        assert_eq!(p.name().parse::<Pattern>(), Ok(p));
        assert_eq!(p.to_string().to_uppercase().parse::<Pattern>(), Ok(p));
        assert_eq!(p.name().parse::<AaMode>(), Ok(AaMode::Fixed(p)));
    }
    assert_eq!(Pattern::parse("center"), Ok(Pattern::Centre));
    assert_eq!(" Adaptive ".parse::<AaMode>(), Ok(AaMode::Adaptive));
    let e = "stratified".parse::<Pattern>().unwrap_err().to_string();
    assert_eq!(
        e,
        "unknown anti-aliasing pattern 'stratified': expected one of \
         centre, grid, random, poisson, jittered, cmj, sobol, zsobol"
    );
    let e = "adaptive".parse::<Pattern>().unwrap_err().to_string();
    assert!(e.contains("'adaptive'"), "{e}");
    let e = "x".parse::<AaMode>().unwrap_err().to_string();
    assert!(e.ends_with("jittered, cmj, sobol, zsobol, adaptive"), "{e}");
}

#[test]
fn adaptive_stops_on_flat_pixels_and_continues_on_edges() {
    assert!(needs_more(&[], 0.01));
    assert!(needs_more(&[0.3], 0.01));
    assert!(!needs_more(&[0.5; 4], 1e-6));
    assert_eq!(variance(&[1.0, 0.0, 1.0, 0.0]), 1.0 / 3.0);
    // An edge pixel, half covered: s² ≈ 1/4·n/(n-1); s²/n falls as rays are added.
    let edge = |n: usize| (0..n).map(|i| (i % 2) as f32).collect::<Vec<_>>();
    assert!(needs_more(&edge(4), 0.01));
    assert!(needs_more(&edge(16), 0.01));
    assert!(!needs_more(&edge(64), 0.01));
}

/// Area of the unit square on the side `(p - c)·n >= 0` of a line (Sutherland–Hodgman clip of
/// the square, then the shoelace formula): the exact coverage of an edge.
fn covered_area(c: [f64; 2], n: [f64; 2]) -> f64 {
    let side = |p: [f64; 2]| (p[0] - c[0]) * n[0] + (p[1] - c[1]) * n[1];
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let mut poly = Vec::new();
    for i in 0..4 {
        let (a, b) = (square[i], square[(i + 1) % 4]);
        let (sa, sb) = (side(a), side(b));
        if sa >= 0.0 {
            poly.push(a);
        }
        if (sa >= 0.0) != (sb >= 0.0) {
            let t = sa / (sa - sb);
            poly.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    let m = poly.len();
    (0..m).map(|i| poly[i][0] * poly[(i + 1) % m][1] - poly[(i + 1) % m][0] * poly[i][1]).sum::<f64>() / 2.0
}

#[test]
fn covered_area_is_exact_for_known_edges() {
    assert!((covered_area([0.5, 0.5], [1.0, 0.0]) - 0.5).abs() < 1e-15);
    assert!((covered_area([0.25, 0.0], [-1.0, 0.0]) - 0.25).abs() < 1e-15);
    let diag = std::f64::consts::FRAC_1_SQRT_2;
    assert!((covered_area([0.5, 0.0], [diag, diag]) - 0.875).abs() < 1e-15);
    assert!((covered_area([2.0, 2.0], [1.0, 1.0])).abs() < 1e-15);
}

/// RMS error of the coverage estimate of a pixel cut by a random edge, over `edges` edges.
fn coverage_rms(pattern: Pattern, n: u32, edges: u32, seed: u64) -> f64 {
    let mut rng = Rng::new(seed, pattern as u64);
    let mut sum = 0.0;
    for _ in 0..edges {
        let c = [rng.next_f64(), rng.next_f64()];
        let angle = std::f64::consts::TAU * rng.next_f64();
        let normal = [angle.cos(), angle.sin()];
        let s = samples(pattern, n, &mut rng);
        let inside =
            s.iter().filter(|p| (p[0] as f64 - c[0]) * normal[0] + (p[1] as f64 - c[1]) * normal[1] >= 0.0).count();
        let err = inside as f64 / s.len() as f64 - covered_area(c, normal);
        sum += err * err;
    }
    (sum / edges as f64).sqrt()
}

#[test]
fn coverage_error_falls_with_samples_and_jittered_beats_random() {
    let edges = 4000;
    let spp = [4u32, 16, 64];
    println!("coverage RMS over {edges} random edges: pattern, spp 4, 16, 64");
    let mut rms = std::collections::HashMap::new();
    for pattern in Pattern::ALL {
        let row: Vec<f64> = spp.iter().map(|&n| coverage_rms(pattern, n, edges, 2024)).collect();
        println!("coverage: {:9} {:.5} {:.5} {:.5}", pattern.name(), row[0], row[1], row[2]);
        if pattern != Pattern::Centre {
            assert!(row[0] > row[1] && row[1] > row[2], "{pattern}: {row:?}");
        }
        rms.insert(pattern, row);
    }
    // Centre is one sample whatever spp: its error is the same at every spp.
    let centre = &rms[&Pattern::Centre];
    assert!(centre[0] == centre[1] && centre[1] == centre[2]);
    // Random converges as 1/√n; stratification does better on edges (~n^-3/4).
    assert!(rms[&Pattern::Jittered][1] < rms[&Pattern::Random][1]);
    assert!(rms[&Pattern::Poisson][1] < rms[&Pattern::Random][1]);
}

/// Correlated multi-jittered sampling (Kensler 2013): for `n = m × k` points, exactly one point
/// in each of the `m × k` coarse cells and one in each of the `n` columns and `n` rows of the
/// fine grid (both 1-D projections stratified), for square and non-square `n` and many patterns.
#[test]
fn cmj_is_stratified_in_the_cells_and_in_both_projections() {
    use ashlar::sampling::cmj;
    for n in [1u32, 2, 3, 4, 6, 7, 12, 16, 30, 64, 100, 256] {
        let (m, k) = cmj::grid(n);
        assert_eq!(m * k, n, "n={n}");
        assert!(m <= k, "n={n}: {m} × {k}");
        for p in 0..50u32 {
            let pts = cmj::pattern(n, p.wrapping_mul(0x9e37_79b9));
            assert_eq!(pts.len(), n as usize);
            let (mut cells, mut cols, mut rows) = (vec![0; n as usize], vec![0; n as usize], vec![0; n as usize]);
            for q in &pts {
                assert!(q.iter().all(|c| (0.0..1.0).contains(c)), "n={n} p={p}: {q:?}");
                let (cx, cy) = ((q[0] * m as f32) as usize, (q[1] * k as f32) as usize);
                cells[cy * m as usize + cx] += 1;
                cols[(q[0] * n as f32) as usize] += 1;
                rows[(q[1] * n as f32) as usize] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "n={n} p={p}: coarse cells {cells:?}");
            assert!(cols.iter().all(|&c| c == 1), "n={n} p={p}: x projection {cols:?}");
            assert!(rows.iter().all(|&c| c == 1), "n={n} p={p}: y projection {rows:?}");
        }
    }
    // Another pattern number, another pattern.
    assert_ne!(cmj::pattern(16, 1), cmj::pattern(16, 2));
}

/// Whether `pts` is a (0, k, 2)-net for k = log2 of their count: every elementary interval of
/// area 2^-k holds one point.
fn is_net(pts: &[[f32; 2]]) -> bool {
    let k = pts.len().trailing_zeros();
    assert!(pts.len().is_power_of_two());
    (0..=k).all(|i| {
        let mut cells = vec![0u32; pts.len()];
        for q in pts {
            let a = (q[0] * (1u32 << i) as f32) as usize;
            let b = (q[1] * (1u32 << (k - i)) as f32) as usize;
            cells[(b << i) | a] += 1;
        }
        cells.iter().all(|&c| c == 1)
    })
}

/// Owen-scrambled Sobol' (Burley 2020): for every seed tried, the first 2^k points are a
/// (0, k, 2)-net: each elementary interval [a/2^i, (a+1)/2^i) × [b/2^j, (b+1)/2^j) with i + j = k
/// (area 2^-k) holds exactly one point; the unscrambled sequence too, and scrambling moves it.
#[test]
fn sobol_first_power_of_two_points_are_a_0_2_net() {
    use ashlar::sampling::sobol;
    for k in 0..=10u32 {
        let raw: Vec<[f32; 2]> =
            (0..1u32 << k).map(|i| sobol::sobol2(i).map(|u| (u >> 8) as f32 / (1u32 << 24) as f32)).collect();
        assert!(is_net(&raw), "unscrambled: 2^{k} points");
        for seed in [0u32, 1, 7, 0xdead_beef, 0x1234_5678, 99_991] {
            assert!(is_net(&sobol::pattern(1 << k, seed)), "seed {seed:#x}: 2^{k} points");
        }
    }
    assert_ne!(sobol::pattern(16, 1), sobol::pattern(16, 2));
    // Not a net for a count that is no power of two, but still inside the unit square.
    assert!(sobol::pattern(12, 3).iter().all(|q| q.iter().all(|c| (0.0..1.0).contains(c))));
}

/// The further dimension pairs (lens, lights): each pair of CMJ and of Sobol' is stratified as
/// the first is, and not correlated with it: a sample's cell in pair 0 does not give its cell in
/// pair d (unshuffled CMJ would put every sample in the same coarse cell in every pair).
#[test]
fn further_dimension_pairs_are_stratified_and_decorrelated() {
    use ashlar::sampling::{cmj, sobol};
    // Which of the n cells (a k × n/k grid) each point is in.
    let cells = |pts: &[[f32; 2]], k: u32, n: u32| -> Vec<usize> {
        pts.iter().map(|q| (q[1] * (n / k) as f32) as usize * k as usize + (q[0] * k as f32) as usize).collect()
    };
    let mut same_cell = [0usize; 2];
    let mut total = [0usize; 2];
    for n in [4u32, 12, 16, 64] {
        let (m, k) = cmj::grid(n);
        for p in 0..20u32 {
            let p = p.wrapping_mul(0x9e37_79b9);
            let first = cmj::pattern(n, p);
            for d in [1u32, 2, 7] {
                let pts: Vec<_> = (0..n).map(|s| cmj::pair(s, m, k, p, d)).collect();
                let (mut seen, mut cols, mut rows) = (cells(&pts, m, n), vec![0; n as usize], vec![0; n as usize]);
                for q in &pts {
                    assert!(q.iter().all(|c| (0.0..1.0).contains(c)), "cmj n={n} d={d}: {q:?}");
                    cols[(q[0] * n as f32) as usize] += 1;
                    rows[(q[1] * n as f32) as usize] += 1;
                }
                let c0 = cells(&first, m, n);
                same_cell[0] += c0.iter().zip(&seen).filter(|(a, b)| a == b).count();
                seen.sort_unstable();
                assert_eq!(seen, (0..n as usize).collect::<Vec<_>>(), "cmj n={n} p={p} d={d}: coarse cells");
                assert!(cols.iter().chain(&rows).all(|&c| c == 1), "cmj n={n} p={p} d={d}: projections");
                // Sobol', 2^k points (12 is none): the 2 × n/2 intervals hold one point each.
                if n.is_power_of_two() {
                    let s0 = sobol::pattern(n, p);
                    let sd: Vec<_> = (0..n).map(|i| sobol::pair(i, p, d)).collect();
                    let mut seen = cells(&sd, 2, n);
                    same_cell[1] += cells(&s0, 2, n).iter().zip(&seen).filter(|(a, b)| a == b).count();
                    seen.sort_unstable();
                    assert_eq!(seen, (0..n as usize).collect::<Vec<_>>(), "sobol n={n} d={d}: intervals");
                    total[1] += n as usize;
                }
                total[0] += n as usize;
            }
        }
    }
    // Independent cells would coincide for 1/n of the samples (n ≥ 4: at most a quarter).
    for ((what, same), total) in ["cmj", "sobol"].iter().zip(same_cell).zip(total) {
        assert!(same * 4 < total, "{what}: {same} of {total} samples in the same cell in pair 0 and pair d");
    }
}

/// Sobol' dimension 1 computed as a superset transform of the index's bits (sobol::sobol2, no
/// loop) is the direction-number recurrence v_k = v_{k−1} ⊕ v_{k−1} >> 1, v_0 = 2^31, written
/// out here, for every 16-bit index and a spread of 32-bit ones.
#[test]
fn sobol_dimension_one_is_the_direction_number_recurrence() {
    use ashlar::sampling::sobol;
    let recurrence = |mut i: u32| {
        let (mut y, mut v) = (0u32, 1u32 << 31);
        while i != 0 {
            if i & 1 != 0 {
                y ^= v;
            }
            i >>= 1;
            v ^= v >> 1;
        }
        y
    };
    let mut rng = Rng::new(11, 0);
    let wide = (0..100_000).map(|_| rng.next_u32());
    for i in (0..1u32 << 16).chain(wide).chain([u32::MAX, 1 << 31]) {
        assert_eq!(sobol::sobol2(i)[1], recurrence(i), "index {i:#x}");
        assert_eq!(sobol::sobol2(i)[0], i.reverse_bits(), "index {i:#x}");
    }
}

/// zsobol (Ahmed & Wonka 2020): one sequence over the image in Z order. At a power-of-two spp
/// every aligned 2^k × 2^k block of pixels (inside a tile) holds a (0, 2k + log2 spp, 2)-net in
/// each dimension pair, and each pixel's own points are a net; so is what plain Sobol' gives a
/// pixel, but its blocks of pixels are not (the control: the property is the pattern's, not any
/// stratified sampler's).
#[test]
fn zsobol_blocks_of_pixels_are_stratified_together() {
    use ashlar::sampling::{sobol, zsobol};
    for spp in [1u32, 2, 4, 16] {
        for seed in [0u32, 7, 0xdead_beef] {
            for k in 0..=3u32 {
                let side = 1u32 << k;
                // Blocks at a few aligned places, the last at the tile's far corner.
                let tile = 1u32 << zsobol::TILE_BITS;
                for (bx, by) in [(0, 0), (side, 0), (3 * side, 5 * side), (tile - side, tile - side)] {
                    for d in [0u32, 1, 3] {
                        let pts: Vec<[f32; 2]> = (0..side * side)
                            .flat_map(|p| {
                                let (x, y) = (bx + p % side, by + p / side);
                                (0..spp).map(move |s| {
                                    if d == 0 {
                                        zsobol::sample(x, y, s, spp, seed)
                                    } else {
                                        zsobol::pair(x, y, s, spp, seed, d)
                                    }
                                })
                            })
                            .collect();
                        assert!(pts.iter().flatten().all(|c| (0.0..1.0).contains(c)));
                        assert!(is_net(&pts), "spp {spp} seed {seed:#x} block {side}² at ({bx}, {by}) pair {d}");
                    }
                }
            }
            for (x, y) in [(0, 0), (5, 9), (300, 2), (16383, 16383)] {
                assert!(is_net(&zsobol::pattern(x, y, spp, seed)), "spp {spp}: pixel ({x}, {y})");
            }
        }
    }
    // Plain Sobol', one seed per pixel: each pixel a net, a 4 × 4 block of 1-spp pixels not.
    let mut rng = Rng::new(3, 0);
    let block: Vec<[f32; 2]> = (0..16).map(|_| sobol::sample(0, rng.next_u32())).collect();
    assert!(!is_net(&block));
}

/// zsobol across tiles, at any spp and far from the origin: pixels at the same place in
/// different tiles get different points (each tile its own seed), other seeds other points, a
/// pixel's points at a spp that is no power of two stay inside the square and apart, and the
/// further pairs are not correlated with the pixel position (the per-pair index shuffle): a
/// sample's cell in pair 0 is its cell in pair d about 1/n of the time.
#[test]
fn zsobol_tiles_seeds_and_pairs() {
    use ashlar::sampling::zsobol;
    let tile = 1u32 << zsobol::TILE_BITS;
    assert_ne!(zsobol::pattern(3, 4, 4, 1), zsobol::pattern(3 + tile, 4, 4, 1));
    assert_ne!(zsobol::pattern(3, 4, 4, 1), zsobol::pattern(3, 4 + tile, 4, 1));
    assert_ne!(zsobol::pattern(3, 4, 4, 1), zsobol::pattern(3, 4, 4, 2));
    for spp in [3u32, 5, 12, 100, (1 << 16) + 3] {
        let pts = zsobol::pattern(16383, 9000, spp.min(4096), 5);
        assert!(pts.iter().flatten().all(|c| (0.0..1.0).contains(c)), "spp {spp}");
        let mut sorted = pts.clone();
        sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
        sorted.dedup();
        assert_eq!(sorted.len(), pts.len(), "spp {spp}: repeated points");
    }
    // The index arithmetic up to counts past the tile's 16 bits and past 2^31 (no rank bits left):
    // sample s of pixel z is index rank·2^L + s, the rank z's low 2t bits, the tile's seed from
    // the rest, so no two pixels of a tile share an index and no two tiles a seed.
    for n in [1u32, 3, 4, 1 << 16, (1 << 16) + 3, 1 << 20, (1 << 31) + 1, u32::MAX] {
        let (l, t) = (zsobol::sample_bits(n), zsobol::tile_bits(n));
        assert!(2 * t + l <= 32, "n {n}");
        let mask = (1u32 << (2 * t)) - 1;
        let (mut inputs, mut outputs) = (std::collections::HashSet::new(), std::collections::HashSet::new());
        for z in [0u32, 1, 2, 3, 5, mask, mask + 1, 0x1234_5678, u32::MAX] {
            for s in [0, n / 2, n - 1] {
                inputs.insert((z, s));
                let (index, seed) = zsobol::locate(z, s, n, 9);
                let rank = z & mask;
                let expect = if l == 32 { s } else { (rank << l) + s };
                assert_eq!(index, expect, "n {n} z {z:#x} s {s}");
                assert_eq!(seed, zsobol::locate(z & !mask, 0, n, 9).1, "n {n} z {z:#x}: one seed per tile");
                outputs.insert((index, seed));
            }
            if z > mask {
                assert_ne!(zsobol::locate(z, 0, n, 9).1, zsobol::locate(z & mask, 0, n, 9).1, "n {n} z {z:#x}");
            }
        }
        // Distinct (pixel, sample) pairs land on distinct (index, seed) pairs (at L = 32 a tile is
        // one pixel, so its own seed tells the pixels apart).
        assert_eq!(outputs.len(), inputs.len(), "n {n}: two samples share an index and a seed");
    }
    let n = 16u32;
    let (mut same, mut total) = (0usize, 0usize);
    for p in 0..64u32 {
        let (x, y) = (p % 8, p / 8);
        for d in [1u32, 2, 5] {
            for s in 0..n {
                let (a, b) = (zsobol::sample(x, y, s, n, 9), zsobol::pair(x, y, s, n, 9, d));
                let cell = |q: [f32; 2]| ((q[1] * 4.0) as u32, (q[0] * 4.0) as u32);
                same += (cell(a) == cell(b)) as usize;
                total += 1;
            }
        }
    }
    assert!(same * 4 < total, "{same} of {total} samples in the same cell in pair 0 and pair d");
}
