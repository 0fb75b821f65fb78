//! Sub-pixel sample patterns for the ray tracer's `--aa`, the adaptive strategy's stopping test,
//! and the seeded random numbers behind them (the notes' "Sampling in Ray Tracing").
//!
//! Every pattern returns points in `[0, 1)²`, the pixel's own coordinates.

use std::fmt;
use std::str::FromStr;

pub mod cmj;
pub mod sobol;
pub mod zsobol;

/// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
/// Algorithms for Random Number Generation", `pcg32_random_r`): 64-bit LCG state, 32-bit
/// xorshift-rotate output. Small, seedable and the same on CPU and in a shader.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rng {
    state: u64,
    inc: u64,
}

impl Rng {
    const MULTIPLIER: u64 = 6364136223846793005;

    /// The generator for `seed` on stream `stream` (`pcg32_srandom_r`); different streams are
    /// independent sequences, e.g. one per pixel.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = Self { state: 0, inc: (stream << 1) | 1 };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(seed);
        rng.next_u32();
        rng
    }

    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(Self::MULTIPLIER).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        xorshifted.rotate_right((old >> 59) as u32)
    }

    /// Uniform in `[0, 1)`: the top 24 bits, so every value is exact in f32 and below 1.
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        let hi = (self.next_u32() as u64) << 21;
        let lo = (self.next_u32() >> 11) as u64;
        (hi | lo) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// A sub-pixel sample pattern (`--aa`; `adaptive` is a strategy over these, see [`AaMode`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pattern {
    /// One ray through the pixel centre, whatever `n`.
    Centre,
    /// The centres of `n` equal-area cells ([`strata`]): √n×√n for a square `n`.
    Grid,
    /// `n` independent uniform points.
    Random,
    /// `n` points no two closer than a minimum distance ([`poisson_disc`]).
    Poisson,
    /// One uniform point in each of the `n` cells of [`strata`].
    Jittered,
    /// Correlated multi-jittered ([`cmj`]): stratified in the `m × n` cells and in both axes.
    Cmj,
    /// Owen-scrambled Sobol' ([`sobol`]): every 2^k points a (0, k, 2)-net.
    Sobol,
    /// Sobol' shared by the image in Z order ([`zsobol`]): each pixel's points as with `Sobol`, and
    /// every 2^k × 2^k block of pixels stratified together, so the error is blue noise.
    ZSobol,
}

/// The `--aa` switch: a fixed pattern, or adaptive super-sampling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AaMode {
    Fixed(Pattern),
    /// A few rays, then more while [`needs_more`] says so, up to `--spp`.
    Adaptive,
}

/// An unknown `--aa` name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParsePatternError {
    name: String,
    expected: &'static str,
}

impl fmt::Display for ParsePatternError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown anti-aliasing pattern '{}': expected one of {}", self.name, self.expected)
    }
}

impl std::error::Error for ParsePatternError {}

impl Pattern {
    pub const ALL: [Pattern; 8] = [
        Pattern::Centre,
        Pattern::Grid,
        Pattern::Random,
        Pattern::Poisson,
        Pattern::Jittered,
        Pattern::Cmj,
        Pattern::Sobol,
        Pattern::ZSobol,
    ];

    /// The `--aa` name.
    pub fn name(self) -> &'static str {
        match self {
            Pattern::Centre => "centre",
            Pattern::Grid => "grid",
            Pattern::Random => "random",
            Pattern::Poisson => "poisson",
            Pattern::Jittered => "jittered",
            Pattern::Cmj => "cmj",
            Pattern::Sobol => "sobol",
            Pattern::ZSobol => "zsobol",
        }
    }

    /// Parse an `--aa` name (case-insensitive; `center` is accepted for `centre`).
    pub fn parse(s: &str) -> Result<Self, ParsePatternError> {
        let lower = s.trim().to_ascii_lowercase();
        let lower = if lower == "center" { "centre".to_string() } else { lower };
        Self::ALL.into_iter().find(|p| p.name() == lower).ok_or_else(|| ParsePatternError {
            name: s.to_string(),
            expected: "centre, grid, random, poisson, jittered, cmj, sobol, zsobol",
        })
    }

    /// How many points [`samples`] returns for a request of `n` (0 is treated as 1).
    pub fn count(self, n: u32) -> usize {
        match self {
            Pattern::Centre => 1,
            _ => n.max(1) as usize,
        }
    }
}

impl FromStr for Pattern {
    type Err = ParsePatternError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

impl fmt::Display for Pattern {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for AaMode {
    type Err = ParsePatternError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim().eq_ignore_ascii_case("adaptive") {
            return Ok(AaMode::Adaptive);
        }
        Pattern::parse(s).map(AaMode::Fixed).map_err(|e| ParsePatternError {
            expected: "centre, grid, random, poisson, jittered, cmj, sobol, zsobol, adaptive",
            ..e
        })
    }
}

/// The sub-pixel sample points of `pattern` for `n` samples per pixel, in `[0, 1)²`;
/// [`Pattern::count`] of them (exactly `n`, except `Centre`: one).
pub fn samples(pattern: Pattern, n: u32, rng: &mut Rng) -> Vec<[f32; 2]> {
    let n = n.max(1);
    match pattern {
        Pattern::Centre => vec![[0.5, 0.5]],
        Pattern::Grid => strata(n).iter().map(|c| c.centre()).collect(),
        Pattern::Random => (0..n).map(|_| [rng.next_f32(), rng.next_f32()]).collect(),
        Pattern::Poisson => poisson_disc(n, rng).points,
        Pattern::Jittered => strata(n).iter().map(|c| c.jitter(rng)).collect(),
        Pattern::Cmj => cmj::pattern(n, rng.next_u32()),
        Pattern::Sobol => sobol::pattern(n, rng.next_u32()),
        // One pixel's points, of an image of a random seed.
        Pattern::ZSobol => zsobol::pattern(0, 0, n, rng.next_u32()),
    }
}

/// A half-open cell `[x0, x1) × [y0, y1)` of the pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub x0: f32,
    pub y0: f32,
    pub x1: f32,
    pub y1: f32,
}

impl Cell {
    pub fn contains(&self, p: [f32; 2]) -> bool {
        p[0] >= self.x0 && p[0] < self.x1 && p[1] >= self.y0 && p[1] < self.y1
    }

    fn centre(&self) -> [f32; 2] {
        [0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1)]
    }

    /// A uniform point of the cell, kept below the upper edges against rounding.
    fn jitter(&self, rng: &mut Rng) -> [f32; 2] {
        let lerp = |a: f32, b: f32, u: f32| (a + u * (b - a)).min(b.next_down()).max(a);
        [lerp(self.x0, self.x1, rng.next_f32()), lerp(self.y0, self.y1, rng.next_f32())]
    }
}

/// `n` equal-area cells tiling the pixel, as square as possible: `⌊√n⌋` rows, the `n` cells
/// shared out between them (`⌈n/rows⌉` or `⌊n/rows⌋` each), every row as tall as its share of
/// the area (`cells/n`), so every cell has area exactly `1/n`. For a square `n` this is the
/// √n×√n grid of the notes; for other `n` it still gives exactly `n` unbiased strata, where a
/// plain grid would need √n to be whole.
pub fn strata(n: u32) -> Vec<Cell> {
    let n = n.max(1);
    let rows = (n as f64).sqrt().floor() as u32;
    let (base, extra) = (n / rows, n % rows);
    let mut cells = Vec::with_capacity(n as usize);
    let mut done = 0;
    for row in 0..rows {
        let cols = base + u32::from(row < extra);
        let (y0, y1) = (done as f32 / n as f32, (done + cols) as f32 / n as f32);
        done += cols;
        for col in 0..cols {
            cells.push(Cell { x0: col as f32 / cols as f32, x1: (col + 1) as f32 / cols as f32, y0, y1 });
        }
    }
    cells
}

/// A Poisson-disc pattern and the minimum distance it guarantees.
#[derive(Clone, Debug, PartialEq)]
pub struct PoissonDisc {
    pub points: Vec<[f32; 2]>,
    /// No two points are closer than this.
    pub min_distance: f32,
    /// The distance first tried, [`POISSON_RADIUS`]`/√n`.
    pub initial_distance: f32,
}

/// The first minimum distance tried is `POISSON_RADIUS / √n`. Random dart throwing saturates
/// the unit square at a disc coverage of about 0.547 (random sequential adsorption), i.e. a
/// distance of about `0.83/√n`; 0.8 (coverage 0.50) still reaches `n` points within
/// [`POISSON_DARTS_PER_POINT`] darts per point in every run of the tests (n = 4…256, none needed
/// relaxing; 0.85 did for 19 of 20 at n = 256). A hexagonal packing would allow `1.07/√n`.
pub const POISSON_RADIUS: f32 = 0.8;
/// Darts thrown per wanted point before the distance is relaxed.
pub const POISSON_DARTS_PER_POINT: u32 = 30;
/// The factor the distance shrinks by when the darts run out.
pub const POISSON_RELAX: f32 = 0.9;

/// Exactly `n` points in `[0, 1)²` by dart throwing (Cook 1986, "Stochastic Sampling in
/// Computer Graphics"): uniform darts, each kept if no kept point is within the minimum
/// distance, found through a background grid of cell `d/2` (Bridson 2007 uses `d/√2`; `d/2`
/// keeps "at most one point per cell" safe against rounding), so a dart checks its 5×5
/// neighbourhood. Plain dart throwing of a fixed
/// distance gives a random count; to hit `n` exactly, the distance starts at
/// [`POISSON_RADIUS`]`/√n` and shrinks by [`POISSON_RELAX`] whenever
/// [`POISSON_DARTS_PER_POINT`]`·n` darts in a row miss (kept points stay valid, as they are
/// farther apart than the new distance). `min_distance` says what was achieved.
pub fn poisson_disc(n: u32, rng: &mut Rng) -> PoissonDisc {
    let n = n.max(1) as usize;
    let initial = POISSON_RADIUS / (n as f32).sqrt();
    let mut d = initial;
    let mut points: Vec<[f32; 2]> = Vec::with_capacity(n);
    while points.len() < n {
        let cell = d / 2.0;
        let dim = (1.0 / cell).ceil() as usize;
        let index = |p: [f32; 2]| {
            let c = |x: f32| ((x / cell) as usize).min(dim - 1);
            (c(p[0]), c(p[1]))
        };
        let mut grid: Vec<Option<usize>> = vec![None; dim * dim];
        for (i, &p) in points.iter().enumerate() {
            let (cx, cy) = index(p);
            grid[cy * dim + cx] = Some(i);
        }
        let mut misses = 0;
        while points.len() < n && misses < POISSON_DARTS_PER_POINT as usize * n {
            let p = [rng.next_f32(), rng.next_f32()];
            let (cx, cy) = index(p);
            let near = (cy.saturating_sub(2)..(cy + 3).min(dim)).any(|y| {
                (cx.saturating_sub(2)..(cx + 3).min(dim)).any(|x| {
                    grid[y * dim + x].is_some_and(|i| {
                        let q = points[i];
                        (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) < d * d
                    })
                })
            });
            if near {
                misses += 1;
            } else {
                grid[cy * dim + cx] = Some(points.len());
                points.push(p);
                misses = 0;
            }
        }
        if points.len() < n {
            d *= POISSON_RELAX;
        }
    }
    PoissonDisc { points, min_distance: d, initial_distance: initial }
}

/// The unbiased sample variance (`n - 1` denominator); 0 for fewer than two samples.
pub fn variance(values: &[f32]) -> f32 {
    if values.len() < 2 {
        return 0.0;
    }
    let n = values.len() as f64;
    let mean = values.iter().map(|&v| v as f64).sum::<f64>() / n;
    let ss: f64 = values.iter().map(|&v| (v as f64 - mean).powi(2)).sum();
    (ss / (n - 1.0)) as f32
}

/// The adaptive strategy's test: shoot more rays while the variance of the pixel's *estimate*
/// (the sample variance of the luminances over their count, `s²/n`) is above `threshold`.
/// The notes test the sample variance itself, but that does not fall with more rays, so an edge
/// pixel would always run to `--spp`; `s²/n` does fall, and stops once the mean is known to
/// within `√threshold`. Fewer than two samples always need more.
pub fn needs_more(luminance: &[f32], threshold: f32) -> bool {
    luminance.len() < 2 || variance(luminance) / luminance.len() as f32 > threshold
}
