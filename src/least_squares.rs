//! The crate's one Levenberg–Marquardt: nonlinear least squares over global unknowns shared
//! by every block of residuals and, optionally, local unknowns of each block (the arrow
//! structure of multiple shooting: a window's initial state acts on that window only).
//! The locals are eliminated block by block through the Schur complement, so a step costs
//! one G x G solve however many windows there are. A problem without locals is one block
//! with none: the same code is then plain dense LM.

use nalgebra::{DMatrix, DVector};

/// Residuals of one block and their Jacobians at the point of linearisation.
pub struct Block {
    pub r: Vec<f64>,
    /// d r / d locals of this block (rows x its locals).
    pub jl: DMatrix<f64>,
    /// d r / d globals (rows x globals; no columns when the globals are frozen).
    pub jg: DMatrix<f64>,
}

/// A least-squares problem: minimise the sum of squared residuals over all blocks.
pub trait LeastSquares: Sync {
    /// Residuals of every block at `globals` and the blocks' `locals`.
    fn residuals(&self, globals: &[f64], locals: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String>;
    /// Jacobians at the point whose residuals are `r`; no global columns unless `free_globals`.
    fn linearise(&self, globals: &[f64], locals: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String>;
    /// Projects the globals onto their bounds (after every step).
    fn bound(&self, _globals: &mut [f64]) {}
}

/// When an accepted step counts as progress; otherwise the fit has converged.
#[derive(Debug, Clone, Copy)]
pub enum Stop {
    /// Chi-square fell by more than this (residuals in units of their noise: a change of 1 is
    /// one standard deviation of a parameter).
    Absolute(f64),
    /// Chi-square fell by more than this fraction.
    Relative(f64),
    /// Chi-square fell by more than `absolute` and by more than `of_excess` of its excess over
    /// the noise (chi2 - n, residuals in units of their noise). A model that misses by far
    /// more than the noise creeps for many iterations at a cost no comparison needs: its
    /// chi-square is then known well enough.
    Excess { absolute: f64, of_excess: f64 },
}

/// The damping schedule and the stopping rule of a fit.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub max_iterations: usize,
    /// Initial Marquardt damping (relative to the normal matrix's diagonal).
    pub lambda: f64,
    /// Factor on the damping after an accepted step, and its floor.
    pub lambda_down: f64,
    pub lambda_min: f64,
    /// Damped steps tried per iteration (the damping grows tenfold after each rejected one).
    pub tries: usize,
    pub stop: Stop,
}

impl Options {
    /// The same fit with its stopping rule's allowance for a misfit model taken away.
    pub fn strict(self) -> Options {
        let stop = match self.stop {
            Stop::Excess { absolute, .. } => Stop::Absolute(absolute),
            other => other,
        };
        Options { stop, ..self }
    }
}

/// Undamped normal equations of the globals with the locals eliminated, at one linearisation.
#[derive(Debug, Clone)]
pub struct Information {
    /// Schur complement J_g'J_g - sum_w B_w' A_w^-1 B_w: the inverse covariance of the globals.
    pub matrix: DMatrix<f64>,
    /// Per block, its gradient of chi2/2 in the globals with its locals eliminated.
    pub scores: Vec<DVector<f64>>,
}

impl Information {
    /// Covariance of the globals (residuals in units of their noise); infinite if singular.
    pub fn covariance(&self) -> DMatrix<f64> {
        let n = self.matrix.nrows();
        self.matrix.clone().try_inverse().unwrap_or_else(|| DMatrix::from_element(n, n, f64::INFINITY))
    }

    /// Cluster-robust (sandwich) covariance with the blocks as clusters: honest when the
    /// residuals within a block are correlated.
    pub fn robust_covariance(&self) -> DMatrix<f64> {
        let n = self.matrix.nrows();
        let inverse = self.covariance();
        let clusters = self.scores.len() as f64;
        let meat = self.scores.iter().fold(DMatrix::<f64>::zeros(n, n), |m, s| m + s * s.transpose());
        &inverse * meat * &inverse * (clusters / (clusters - n as f64).max(1.0))
    }
}

/// The result of a fit.
#[derive(Debug, Clone)]
pub struct Solution {
    pub globals: Vec<f64>,
    pub locals: Vec<Vec<f64>>,
    /// Residuals of every block at the solution, and their sum of squares.
    pub residuals: Vec<Vec<f64>>,
    pub chi2: f64,
    pub iterations: usize,
    /// Of the last linearisation (empty when the globals were frozen).
    pub information: Information,
}

impl Solution {
    pub fn n_residuals(&self) -> usize {
        self.residuals.iter().map(Vec::len).sum()
    }
}

fn sum_of_squares(r: &[Vec<f64>]) -> f64 {
    r.iter().flatten().map(|v| v * v).sum()
}

/// Per block: A = Jl'Jl, B = Jl'Jg, Jl'r; over all: Jg'Jg and Jg'r.
struct Normal {
    per_block: Vec<(DMatrix<f64>, DMatrix<f64>, DVector<f64>)>,
    gg: DMatrix<f64>,
    g: DVector<f64>,
}

impl Normal {
    fn new(blocks: &[Block], ng: usize) -> Normal {
        let mut gg = DMatrix::<f64>::zeros(ng, ng);
        let mut g = DVector::<f64>::zeros(ng);
        let per_block = blocks
            .iter()
            .map(|b| {
                let r = DVector::from_column_slice(&b.r);
                gg += b.jg.transpose() * &b.jg;
                g += b.jg.transpose() * &r;
                (b.jl.transpose() * &b.jl, b.jl.transpose() * &b.jg, b.jl.transpose() * &r)
            })
            .collect();
        Normal { per_block, gg, g }
    }
}

fn inverse_or_zero(m: DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    m.try_inverse().unwrap_or_else(|| DMatrix::zeros(n, n))
}

/// Marquardt damping: the diagonal scaled by 1 + lambda.
fn damped(m: &DMatrix<f64>, lambda: f64) -> DMatrix<f64> {
    let mut d = m.clone();
    for i in 0..d.nrows() {
        d[(i, i)] += lambda * m[(i, i)].max(1e-12);
    }
    d
}

/// The undamped Schur complement and the blocks' scores of one linearisation.
pub fn information(blocks: &[Block]) -> Information {
    Information::of(&Normal::new(blocks, blocks.first().map_or(0, |b| b.jg.ncols())), blocks)
}

impl Information {
    fn of(normal: &Normal, blocks: &[Block]) -> Information {
        let mut matrix = normal.gg.clone();
        let mut scores = Vec::with_capacity(blocks.len());
        for ((a, b, rl), block) in normal.per_block.iter().zip(blocks) {
            let ainv = inverse_or_zero(a.clone());
            matrix -= b.transpose() * &ainv * b;
            scores.push(block.jg.transpose() * DVector::from_column_slice(&block.r) - b.transpose() * &ainv * rl);
        }
        Information { matrix, scores }
    }
}

/// One damped step: globals from the Schur complement, then each block's locals.
fn step(normal: &Normal, lambda: f64) -> Option<(DVector<f64>, Vec<DVector<f64>>)> {
    let ng = normal.g.len();
    let mut s = damped(&normal.gg, lambda);
    let mut rhs = normal.g.clone();
    let mut inverses = Vec::with_capacity(normal.per_block.len());
    for (a, b, rl) in &normal.per_block {
        let ainv = inverse_or_zero(damped(a, lambda));
        s -= b.transpose() * &ainv * b;
        rhs -= b.transpose() * &ainv * rl;
        inverses.push(ainv);
    }
    let dg = if ng > 0 { s.lu().solve(&(-rhs))? } else { DVector::zeros(0) };
    let dl = normal.per_block.iter().zip(&inverses).map(|((_, b, rl), ainv)| -(ainv * (rl + b * &dg))).collect();
    Some((dg, dl))
}

/// Levenberg–Marquardt from `globals` and `locals`; the globals stay fixed unless `free_globals`.
pub fn minimise(
    problem: &impl LeastSquares,
    globals: Vec<f64>,
    locals: Vec<Vec<f64>>,
    free_globals: bool,
    options: &Options,
) -> Result<Solution, String> {
    let mut g = globals;
    let mut l = locals;
    let mut r = problem.residuals(&g, &l)?;
    let mut chi2 = sum_of_squares(&r);
    let ng = if free_globals { g.len() } else { 0 };
    let mut info = Information { matrix: DMatrix::zeros(ng, ng), scores: vec![] };
    let unknowns = ng + l.iter().map(Vec::len).sum::<usize>();
    let n_residuals = r.iter().map(Vec::len).sum::<usize>() as f64;
    let mut lambda = options.lambda;
    let mut iterations = 0;
    while unknowns > 0 && iterations < options.max_iterations {
        iterations += 1;
        let blocks = problem.linearise(&g, &l, &r, free_globals)?;
        let normal = Normal::new(&blocks, ng);
        info = Information::of(&normal, &blocks);
        let mut improved = false;
        for _ in 0..options.tries {
            let Some((dg, dl)) = step(&normal, lambda) else {
                lambda *= 10.0;
                continue;
            };
            let mut g_new = g.clone();
            for (v, d) in g_new.iter_mut().zip(dg.iter()) {
                *v += d;
            }
            problem.bound(&mut g_new);
            let l_new: Vec<Vec<f64>> = l.iter().zip(&dl).map(|(lw, d)| lw.iter().zip(d.iter()).map(|(v, d)| v + d).collect()).collect();
            let r_new = problem.residuals(&g_new, &l_new)?;
            let chi2_new = sum_of_squares(&r_new);
            if chi2_new.is_finite() && chi2_new < chi2 {
                improved = match options.stop {
                    Stop::Absolute(tol) => chi2 - chi2_new > tol,
                    Stop::Relative(tol) => (chi2 - chi2_new) / chi2.max(1e-300) > tol,
                    Stop::Excess { absolute, of_excess } => chi2 - chi2_new > absolute.max(of_excess * (chi2_new - n_residuals)),
                };
                (g, l, r, chi2) = (g_new, l_new, r_new, chi2_new);
                lambda = (lambda * options.lambda_down).max(options.lambda_min);
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    Ok(Solution { globals: g, locals: l, residuals: r, chi2, iterations, information: info })
}

/// Runs `f` over 0..n on up to `threads` threads, keeping the order.
pub fn par_map<T: Send>(n: usize, threads: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = threads.clamp(1, n.max(1));
    let chunk = n.div_ceil(threads);
    std::thread::scope(|scope| {
        let f = &f;
        let handles: Vec<_> = (0..threads)
            .map(|t| scope.spawn(move || (t * chunk..((t + 1) * chunk).min(n)).map(f).collect::<Vec<T>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("worker thread")).collect()
    })
}

/// All cores of the machine.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

#[cfg(test)]
mod tests {
    use super::*;

    const OPTIONS: Options = Options { max_iterations: 100, lambda: 1e-3, lambda_down: 0.3, lambda_min: 1e-12, tries: 12, stop: Stop::Relative(1e-14) };

    /// Rosenbrock as least squares: r = (10 (y - x^2), 1 - x), minimum 0 at (1, 1).
    struct Rosenbrock {
        bounds: Option<[f64; 2]>,
    }

    impl LeastSquares for Rosenbrock {
        fn residuals(&self, g: &[f64], _: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
            Ok(vec![vec![10.0 * (g[1] - g[0] * g[0]), 1.0 - g[0]]])
        }
        fn linearise(&self, g: &[f64], _: &[Vec<f64>], r: &[Vec<f64>], free: bool) -> Result<Vec<Block>, String> {
            let jg = if free { DMatrix::from_row_slice(2, 2, &[-20.0 * g[0], 10.0, -1.0, 0.0]) } else { DMatrix::zeros(2, 0) };
            Ok(vec![Block { r: r[0].clone(), jl: DMatrix::zeros(2, 0), jg }])
        }
        fn bound(&self, g: &mut [f64]) {
            if let Some([lo, hi]) = self.bounds {
                g[0] = g[0].clamp(lo, hi);
            }
        }
    }

    #[test]
    fn finds_a_known_minimum() {
        let s = minimise(&Rosenbrock { bounds: None }, vec![-1.2, 1.0], vec![vec![]], true, &OPTIONS).unwrap();
        assert!((s.globals[0] - 1.0).abs() < 1e-6 && (s.globals[1] - 1.0).abs() < 1e-6, "{:?}", s.globals);
        assert!(s.chi2 < 1e-12);
    }

    #[test]
    fn respects_bounds() {
        // With x <= 0.5 the constrained minimum lies on the bound, at y = x^2, chi2 = 0.25.
        // Steps are clamped, not projected, so a coupled unknown converges only near it.
        let s = minimise(&Rosenbrock { bounds: Some([-2.0, 0.5]) }, vec![-1.2, 1.0], vec![vec![]], true, &OPTIONS).unwrap();
        assert_eq!(s.globals[0], 0.5);
        assert!((s.globals[1] - 0.25).abs() < 1e-3, "{:?}", s.globals);
        assert!((s.chi2 - 0.25).abs() < 1e-4, "{}", s.chi2);
    }

    #[test]
    fn frozen_globals_do_not_move() {
        let s = minimise(&Rosenbrock { bounds: None }, vec![0.0, 0.0], vec![vec![]], false, &OPTIONS).unwrap();
        assert_eq!((s.globals, s.iterations), (vec![0.0, 0.0], 0));
    }

    /// Rosenbrock beside a residual no parameter reaches: a model missing by far more than the noise.
    struct Misfit;

    impl LeastSquares for Misfit {
        fn residuals(&self, g: &[f64], l: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
            let mut r = Rosenbrock { bounds: None }.residuals(g, l)?;
            r[0].push(100.0);
            Ok(r)
        }
        fn linearise(&self, g: &[f64], l: &[Vec<f64>], r: &[Vec<f64>], free: bool) -> Result<Vec<Block>, String> {
            let mut b = Rosenbrock { bounds: None }.linearise(g, l, &[r[0][..2].to_vec()], free)?.remove(0);
            b.r.push(100.0);
            b.jl = DMatrix::zeros(3, 0);
            b.jg = b.jg.insert_row(2, 0.0);
            Ok(vec![b])
        }
    }

    #[test]
    fn a_misfit_model_stops_once_its_gains_are_small_against_its_excess() {
        let absolute = Options { stop: Stop::Absolute(1e-12), ..OPTIONS };
        let excess = Options { stop: Stop::Excess { absolute: 1e-12, of_excess: 1e-5 }, ..OPTIONS };
        let full = minimise(&Misfit, vec![-1.2, 1.0], vec![vec![]], true, &absolute).unwrap();
        let early = minimise(&Misfit, vec![-1.2, 1.0], vec![vec![]], true, &excess).unwrap();
        assert!((full.chi2 - 1e4).abs() < 1e-9, "{}", full.chi2);
        assert!(early.iterations < full.iterations, "{} vs {} iterations", early.iterations, full.iterations);
        // Stopped where a step gains less than 1e-5 of the excess (1e4), in the creeping valley:
        // its chi-square is still known to 1e-3 of the excess, far better than a comparison needs.
        assert!(early.chi2 - full.chi2 < 1e-3 * 1e4, "{} vs {}", early.chi2, full.chi2);
        // Without a floor the same rule is the absolute one.
        let plain = Options { stop: Stop::Excess { absolute: 1e-12, of_excess: 0.0 }, ..OPTIONS };
        let a = minimise(&Misfit, vec![-1.2, 1.0], vec![vec![]], true, &plain).unwrap();
        assert_eq!((a.iterations, a.globals), (full.iterations, full.globals));
    }

    /// A linear arrow problem: block w's residuals depend on 2 globals and 2 locals of its own.
    fn arrow_blocks() -> Vec<Block> {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        (0..4)
            .map(|_| Block { r: (0..6).map(|_| next()).collect(), jl: DMatrix::from_fn(6, 2, |_, _| next()), jg: DMatrix::from_fn(6, 2, |_, _| next()) })
            .collect()
    }

    /// The same problem as one dense Jacobian over [globals, locals of block 0, 1, ...].
    fn dense(blocks: &[Block]) -> (DMatrix<f64>, DVector<f64>) {
        let rows: usize = blocks.iter().map(|b| b.r.len()).sum();
        let cols = 2 + 2 * blocks.len();
        let mut j = DMatrix::zeros(rows, cols);
        let mut r = DVector::zeros(rows);
        let mut row = 0;
        for (w, b) in blocks.iter().enumerate() {
            for k in 0..b.r.len() {
                r[row] = b.r[k];
                for c in 0..2 {
                    j[(row, c)] = b.jg[(k, c)];
                    j[(row, 2 + 2 * w + c)] = b.jl[(k, c)];
                }
                row += 1;
            }
        }
        (j, r)
    }

    #[test]
    fn schur_step_and_information_match_a_dense_solve() {
        let blocks = arrow_blocks();
        let (j, r) = dense(&blocks);
        let jtj = j.transpose() * &j;
        let lambda = 0.1;
        let expected = damped(&jtj, lambda).lu().solve(&(-(j.transpose() * &r))).unwrap();
        let (dg, dl) = step(&Normal::new(&blocks, 2), lambda).unwrap();
        for c in 0..2 {
            assert!((dg[c] - expected[c]).abs() < 1e-10, "global {c}");
            for (w, d) in dl.iter().enumerate() {
                assert!((d[c] - expected[2 + 2 * w + c]).abs() < 1e-10, "local {c} of block {w}");
            }
        }
        // Covariance of the globals = the globals' corner of the dense inverse.
        let dense_cov = jtj.try_inverse().unwrap();
        let cov = information(&blocks).covariance();
        for a in 0..2 {
            for b in 0..2 {
                assert!((cov[(a, b)] - dense_cov[(a, b)]).abs() < 1e-9 * dense_cov[(a, b)].abs().max(1.0));
            }
        }
    }

    /// The linear arrow problem as a `LeastSquares`: one LM step from anywhere solves it.
    struct Linear(Vec<Block>);

    impl LeastSquares for Linear {
        fn residuals(&self, g: &[f64], l: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
            let gv = DVector::from_column_slice(g);
            Ok(self.0.iter().zip(l).map(|(b, lw)| (DVector::from_column_slice(&b.r) + &b.jg * &gv + &b.jl * DVector::from_column_slice(lw)).as_slice().to_vec()).collect())
        }
        fn linearise(&self, _: &[f64], _: &[Vec<f64>], r: &[Vec<f64>], free: bool) -> Result<Vec<Block>, String> {
            Ok(self.0.iter().zip(r).map(|(b, rw)| Block { r: rw.clone(), jl: b.jl.clone(), jg: if free { b.jg.clone() } else { DMatrix::zeros(b.r.len(), 0) } }).collect())
        }
    }

    #[test]
    fn arrow_problem_reaches_the_dense_least_squares_solution() {
        let blocks = arrow_blocks();
        let (j, r) = dense(&blocks);
        let expected = (j.transpose() * &j).lu().solve(&(-(j.transpose() * &r))).unwrap();
        let s = minimise(&Linear(blocks), vec![0.0; 2], vec![vec![0.0; 2]; 4], true, &OPTIONS).unwrap();
        for c in 0..2 {
            assert!((s.globals[c] - expected[c]).abs() < 1e-8);
            for w in 0..4 {
                assert!((s.locals[w][c] - expected[2 + 2 * w + c]).abs() < 1e-8);
            }
        }
    }
}
