//! Where the pair passes' time goes on this CPU: a probe for issue 6's goal of 5e7 pair
//! interactions a second per core, not a benchmark of the product (`hugoniot bench` is).
//!
//!     cargo run --release -p hugoniot --example pair_probe -- examples/bench_impact_3d.toml
//!
//! It runs three steps of a 3D scenario and then, on one thread:
//! 1. times the real pass 1 and pass 2 (`kinematics`, `momentum_energy`), per pair;
//! 2. a plain model of pass 2 (strength, gradient correction, cubic spline, Monaghan
//!    viscosity; one chunk of lanes at a time, as the real pass) in f64 and in f32: what
//!    single precision would give;
//! 3. a plain model of pass 1 (the kernel, the velocity-gradient and correction sums) in
//!    f64 and in f32;
//! 4. pass 2's model's gather alone: from one array per quantity, from one 192-byte row per
//!    particle, and with every neighbour index folded into the first 256 particles (all the
//!    data in the caches): whether the gather waits on memory or on its own instructions;
//! 5. how far the f32 model's sums fall from the f64 model's (root-mean-square over the
//!    particles: after three steps, where only the contact zone carries stress, so a
//!    first look, not a measure of a long run's error).
//!
//! The model's numbers are its own (a fixed L, alpha = beta = 1): its times matter, and
//! the f32 model against the f64 one.

use hugoniot::simulation::Simulation;
use std::time::Instant;

const CHUNK: usize = 64;
const W: usize = 8;
/// [xx, yy, zz, xy, yz, zx] of a symmetric 3 x 3 entry.
const SYM: [[usize; 3]; 3] = [[0, 3, 5], [3, 1, 4], [5, 4, 2]];

/// One particle's row: x, v, h, c, rho, m, sigma (6), L/2 (6), two pads.
#[repr(C, align(64))]
#[derive(Clone, Copy)]
struct Row([f64; 24]);

macro_rules! model {
    ($m:ident, $t:ty) => {
        mod $m {
            use super::{Row, CHUNK, SYM, W};
            type T = $t;

            pub struct Data {
                pub x: Vec<[f64; 3]>,
                pub v: Vec<[T; 3]>,
                /// h, c, rho, m.
                pub rec: Vec<[T; 4]>,
                /// sigma = S - p I as [xx, yy, zz, xy, yz, zx].
                pub s: Vec<[T; 6]>,
                pub l: Vec<[T; 6]>,
                /// The same, a row per particle (read by the f64 model's row gather only).
                pub rows: Vec<Row>,
            }

            pub struct Lanes {
                x: [[T; CHUNK]; 3],
                v: [[T; CHUNK]; 3],
                h: [T; CHUNK],
                c: [T; CHUNK],
                rho: [T; CHUNK],
                m: [T; CHUNK],
                s: [[T; CHUNK]; 6],
                l: [[T; CHUNK]; 6],
                r: [T; CHUNK],
                ih: [T; CHUNK],
                ir: [T; CHUNK],
                iden: [T; CHUNK],
                irb: [T; CHUNK],
                irr: [T; CHUNK],
                f: [T; CHUNK],
                acc: [[T; CHUNK]; 3],
                de: [T; CHUNK],
                sacc: [[T; W]; 3],
                sde: [T; W],
            }

            impl Lanes {
                pub fn new() -> Box<Self> {
                    let z = [0.0; CHUNK];
                    Box::new(Lanes {
                        x: [z; 3],
                        v: [z; 3],
                        h: z,
                        c: z,
                        rho: z,
                        m: z,
                        s: [z; 6],
                        l: [z; 6],
                        r: z,
                        ih: z,
                        ir: z,
                        iden: z,
                        irb: z,
                        irr: z,
                        f: z,
                        acc: [z; 3],
                        de: z,
                        sacc: [[0.0; W]; 3],
                        sde: [0.0; W],
                    })
                }
            }

            /// The gather from one array per quantity, one neighbour at a time: what pass 2
            /// reads of a neighbour, or with ALL false only what pass 1 reads (x, v, h, rho, m).
            #[inline(always)]
            fn gather_arrays<const ALL: bool>(d: &Data, i: usize, idx: &[u32], ln: &mut Lanes) {
                let (xi, vi, ri) = (d.x[i], d.v[i], d.rec[i]);
                let n = d.x.len().min(d.v.len()).min(d.rec.len());
                let n = if ALL {
                    n.min(d.s.len()).min(d.l.len())
                } else {
                    n
                };
                assert!(
                    idx.iter().all(|&j| (j as usize) < n),
                    "a neighbour beyond the arrays"
                );
                for (q, &j) in idx.iter().enumerate() {
                    let j = j as usize;
                    // SAFETY: j < n, checked above.
                    let (xj, vj, rj) = unsafe {
                        (
                            d.x.get_unchecked(j),
                            d.v.get_unchecked(j),
                            d.rec.get_unchecked(j),
                        )
                    };
                    for a in 0..3 {
                        ln.x[a][q] = (xi[a] - xj[a]) as T;
                        ln.v[a][q] = vi[a] - vj[a];
                    }
                    ln.h[q] = 0.5 * (ri[0] + rj[0]);
                    ln.rho[q] = rj[2];
                    ln.m[q] = rj[3];
                    if ALL {
                        // SAFETY: as above.
                        let (sj, lj) = unsafe { (d.s.get_unchecked(j), d.l.get_unchecked(j)) };
                        ln.c[q] = 0.5 * (ri[1] + rj[1]);
                        for c in 0..6 {
                            ln.s[c][q] = sj[c];
                            ln.l[c][q] = lj[c];
                        }
                    }
                }
            }

            /// The gather from the rows, four neighbours at a time: six aligned loads of
            /// four doubles each, transposed (AVX2).
            #[cfg(target_arch = "x86_64")]
            #[inline(always)]
            unsafe fn gather_rows(d: &Data, i: usize, idx: &[u32], ln: &mut Lanes) {
                use std::arch::x86_64::*;
                // The stores below write four f64 into the lanes: the f64 model only.
                assert_eq!(
                    std::mem::size_of::<T>(),
                    8,
                    "the rows' gather is the f64 model's"
                );
                let me = &d.rows[i].0;
                let len = idx.len();
                let whole = len / 4 * 4;
                for q0 in (0..whole).step_by(4) {
                    let r: [*const f64; 4] =
                        std::array::from_fn(|k| d.rows[idx[q0 + k] as usize].0.as_ptr());
                    for g in 0..6 {
                        let a = _mm256_load_pd(r[0].add(4 * g));
                        let b = _mm256_load_pd(r[1].add(4 * g));
                        let c = _mm256_load_pd(r[2].add(4 * g));
                        let e = _mm256_load_pd(r[3].add(4 * g));
                        let (t0, t1) = (_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b));
                        let (t2, t3) = (_mm256_unpacklo_pd(c, e), _mm256_unpackhi_pd(c, e));
                        let out = [
                            _mm256_permute2f128_pd(t0, t2, 0x20),
                            _mm256_permute2f128_pd(t1, t3, 0x20),
                            _mm256_permute2f128_pd(t0, t2, 0x31),
                            _mm256_permute2f128_pd(t1, t3, 0x31),
                        ];
                        for (k, &o) in out.iter().enumerate() {
                            let comp = 4 * g + k;
                            let own = _mm256_set1_pd(me[comp]);
                            let (dst, val): (&mut [T; CHUNK], __m256d) = match comp {
                                0..=2 => (&mut ln.x[comp], _mm256_sub_pd(own, o)),
                                3..=5 => (&mut ln.v[comp - 3], _mm256_sub_pd(own, o)),
                                6 | 7 => {
                                    let mean =
                                        _mm256_mul_pd(_mm256_set1_pd(0.5), _mm256_add_pd(own, o));
                                    (if comp == 6 { &mut ln.h } else { &mut ln.c }, mean)
                                }
                                8 => (&mut ln.rho, o),
                                9 => (&mut ln.m, o),
                                10..=15 => (&mut ln.s[comp - 10], o),
                                16..=21 => (&mut ln.l[comp - 16], o),
                                _ => continue,
                            };
                            _mm256_storeu_pd(dst.as_mut_ptr().add(q0) as *mut f64, val);
                        }
                    }
                }
                for q in whole..len {
                    let rj = &d.rows[idx[q] as usize].0;
                    for a in 0..3 {
                        ln.x[a][q] = (me[a] - rj[a]) as T;
                        ln.v[a][q] = (me[3 + a] - rj[3 + a]) as T;
                    }
                    ln.h[q] = (0.5 * (me[6] + rj[6])) as T;
                    ln.c[q] = (0.5 * (me[7] + rj[7])) as T;
                    ln.rho[q] = rj[8] as T;
                    ln.m[q] = rj[9] as T;
                    for c in 0..6 {
                        ln.s[c][q] = rj[10 + c] as T;
                        ln.l[c][q] = rj[16 + c] as T;
                    }
                }
            }

            /// One chunk: the gather (ROWS: from the rows), then, unless GATHER_ONLY, pass
            /// 2's pair arithmetic; the results summed lane by lane.
            #[inline(always)]
            fn chunk<const GATHER_ONLY: bool, const ROWS: bool>(
                d: &Data,
                i: usize,
                idx: &[u32],
                ln: &mut Lanes,
            ) {
                let len = idx.len();
                #[cfg(target_arch = "x86_64")]
                if ROWS {
                    // SAFETY: AVX2 (the caller's target feature); gather_rows checks T is f64.
                    unsafe { gather_rows(d, i, idx, ln) }
                } else {
                    gather_arrays::<true>(d, i, idx, ln)
                }
                #[cfg(not(target_arch = "x86_64"))]
                gather_arrays::<true>(d, i, idx, ln);
                if GATHER_ONLY {
                    for q in 0..len {
                        let mut t = ln.h[q] + ln.c[q] + ln.rho[q] + ln.m[q];
                        for a in 0..3 {
                            t += ln.x[a][q] + ln.v[a][q];
                        }
                        for c in 0..6 {
                            t += ln.s[c][q] + ln.l[c][q];
                        }
                        ln.de[q] = t;
                    }
                } else {
                    arithmetic(d, i, len, ln);
                }
                let end = len.div_ceil(W) * W;
                for q in len..end {
                    for a in 0..3 {
                        ln.acc[a][q] = 0.0;
                    }
                    ln.de[q] = 0.0;
                }
                let (mut sacc, mut sde) = (ln.sacc, ln.sde);
                for blk in (0..end).step_by(W) {
                    for l in 0..W {
                        for a in 0..3 {
                            sacc[a][l] += ln.acc[a][blk + l];
                        }
                        sde[l] += ln.de[blk + l];
                    }
                }
                (ln.sacc, ln.sde) = (sacc, sde);
            }

            /// Pass 2's pair arithmetic over lanes 0..len, as the real pass forms it.
            #[inline(always)]
            fn arithmetic(d: &Data, i: usize, len: usize, ln: &mut Lanes) {
                let rhoi = d.rec[i][2];
                let (si, li) = (d.s[i], d.l[i]);
                let eta2: T = 0.01;
                for q in 0..len {
                    let r2 =
                        ln.x[0][q] * ln.x[0][q] + ln.x[1][q] * ln.x[1][q] + ln.x[2][q] * ln.x[2][q];
                    let r = r2.sqrt();
                    ln.r[q] = r;
                    let h = ln.h[q];
                    let rs = if r > 0.0 { r } else { 1.0 };
                    let den = r2 + eta2 * h * h;
                    let rb = 0.5 * (rhoi + ln.rho[q]);
                    let rr = rhoi * ln.rho[q];
                    let (hr, db) = (h * rs, den * rb);
                    let c = hr * db;
                    let inv = 1.0 / (c * rr);
                    let ic = inv * rr;
                    let (ihr, idb) = (ic * db, ic * hr);
                    ln.irr[q] = inv * c;
                    ln.ih[q] = ihr * rs;
                    ln.ir[q] = ihr * h;
                    ln.iden[q] = idb * rb;
                    ln.irb[q] = idb * den;
                }
                let sigma = std::f64::consts::FRAC_1_PI as T;
                for q in 0..len {
                    let ih = ln.ih[q];
                    let u = ln.r[q] * ih;
                    let a = (2.0 - u).max(0.0);
                    let b = (1.0 - u).max(0.0);
                    let ds = -0.75 * a * a + 3.0 * b * b;
                    let ih2 = ih * ih;
                    let g = sigma * ih2 * ih2 * ds * ln.ir[q];
                    ln.f[q] = if ln.r[q] > 0.0 { g } else { 0.0 };
                }
                for q in 0..len {
                    let f = ln.f[q];
                    let g0: [T; 3] = std::array::from_fn(|a| f * ln.x[a][q]);
                    let mut g = [0.0; 3];
                    for a in 0..3 {
                        let mut s = 0.0;
                        for b in 0..3 {
                            s += (li[SYM[a][b]] + ln.l[SYM[a][b]][q]) * g0[b];
                        }
                        g[a] = s;
                    }
                    let mut vx = 0.0;
                    let mut vg = 0.0;
                    for a in 0..3 {
                        vx += ln.v[a][q] * ln.x[a][q];
                        vg += ln.v[a][q] * g[a];
                    }
                    let mu = ln.h[q] * vx.min(0.0) * ln.iden[q];
                    let pi = (-ln.c[q] * mu + mu * mu) * ln.irb[q];
                    let m = ln.m[q];
                    let w = m * ln.irr[q];
                    let mut work = 0.0;
                    for a in 0..3 {
                        let mut t = 0.0;
                        for b in 0..3 {
                            let k = SYM[a][b];
                            t += (si[k] + ln.s[k][q]) * g[b];
                            work += si[k] * ln.v[a][q] * g[b];
                        }
                        ln.acc[a][q] = w * t - m * pi * g[a];
                    }
                    ln.de[q] = -w * work + 0.5 * (m * pi) * vg;
                }
            }

            /// Pass 1's partial sums: A = sum V v_ij (x) g and M = -sum V x_ij (x) g.
            pub struct Sums1 {
                a: [[[T; W]; 3]; 3],
                m: [[[T; W]; 3]; 3],
            }

            /// A plain model of pass 1 over one chunk (the kernel, A and M), as the real
            /// pass forms it.
            #[inline(always)]
            fn pass1_chunk(d: &Data, i: usize, idx: &[u32], ln: &mut Lanes, s1: &mut Sums1) {
                let len = idx.len();
                gather_arrays::<false>(d, i, idx, ln);
                for q in 0..len {
                    let r2 =
                        ln.x[0][q] * ln.x[0][q] + ln.x[1][q] * ln.x[1][q] + ln.x[2][q] * ln.x[2][q];
                    let r = r2.sqrt();
                    ln.r[q] = r;
                    let h = ln.h[q];
                    let rs = if r > 0.0 { r } else { 1.0 };
                    let hr = h * rs;
                    let rho = ln.rho[q];
                    let inv = 1.0 / (hr * rho);
                    let ihr = inv * rho;
                    ln.ih[q] = ihr * rs;
                    ln.ir[q] = ihr * h;
                    ln.irb[q] = inv * hr;
                }
                let sigma = std::f64::consts::FRAC_1_PI as T;
                for q in 0..len {
                    let ih = ln.ih[q];
                    let u = ln.r[q] * ih;
                    let a = (2.0 - u).max(0.0);
                    let b = (1.0 - u).max(0.0);
                    let shape = 0.25 * a * a * a - b * b * b;
                    let ds = -0.75 * a * a + 3.0 * b * b;
                    let norm = sigma * ih * ih * ih;
                    ln.iden[q] = norm * shape;
                    let g = norm * ih * ds * ln.ir[q];
                    ln.f[q] = if ln.r[q] > 0.0 { g } else { 0.0 };
                }
                for q in 0..len {
                    ln.irr[q] = ln.m[q] * ln.irb[q] * ln.f[q];
                }
                let end = len.div_ceil(W) * W;
                for q in len..end {
                    ln.irr[q] = 0.0;
                    for a in 0..3 {
                        ln.x[a][q] = 0.0;
                        ln.v[a][q] = 0.0;
                    }
                }
                for a in 0..3 {
                    let mut sa = s1.a[a];
                    for blk in (0..end).step_by(W) {
                        for l in 0..W {
                            let q = blk + l;
                            let va = ln.irr[q] * ln.v[a][q];
                            for b in 0..3 {
                                sa[b][l] += va * ln.x[b][q];
                            }
                        }
                    }
                    s1.a[a] = sa;
                }
                let mut sm = s1.m;
                for blk in (0..end).step_by(W) {
                    for l in 0..W {
                        let q = blk + l;
                        let vf = ln.irr[q];
                        for a in 0..3 {
                            let xa = vf * ln.x[a][q];
                            for b in a..3 {
                                sm[a][b][l] -= xa * ln.x[b][q];
                            }
                        }
                    }
                }
                s1.m = sm;
            }

            #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2,avx"))]
            unsafe fn particle1(
                d: &Data,
                i: usize,
                list: &[u32],
                ln: &mut Lanes,
                s1: &mut Sums1,
            ) -> f64 {
                s1.a = [[[0.0; W]; 3]; 3];
                s1.m = [[[0.0; W]; 3]; 3];
                for c in list.chunks(CHUNK) {
                    pass1_chunk(d, i, c, ln, s1);
                }
                (s1.a[0][1].iter().sum::<T>() + s1.m[0][0].iter().sum::<T>()) as f64
            }

            /// Pass 1's model over every particle; the seconds it took and a checksum.
            pub fn run1(d: &Data, lists: &[Vec<u32>]) -> (f64, f64) {
                let mut ln = Lanes::new();
                let mut s1 = Sums1 {
                    a: [[[0.0; W]; 3]; 3],
                    m: [[[0.0; W]; 3]; 3],
                };
                let t0 = std::time::Instant::now();
                let mut sum = 0.0;
                for (i, l) in lists.iter().enumerate() {
                    // SAFETY: main checks AVX2 before it calls this.
                    sum += unsafe { particle1(d, i, l, &mut ln, &mut s1) };
                }
                (t0.elapsed().as_secs_f64(), sum)
            }

            #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2,avx"))]
            unsafe fn particle<const G: bool, const R: bool>(
                d: &Data,
                i: usize,
                list: &[u32],
                ln: &mut Lanes,
            ) -> f64 {
                ln.sacc = [[0.0; W]; 3];
                ln.sde = [0.0; W];
                for c in list.chunks(CHUNK) {
                    chunk::<G, R>(d, i, c, ln);
                }
                (ln.sacc[0].iter().sum::<T>() + ln.sde.iter().sum::<T>()) as f64
            }

            /// Every particle's acceleration and energy rate (the model's), untimed.
            pub fn sums(d: &Data, lists: &[Vec<u32>]) -> Vec<[f64; 4]> {
                let mut ln = Lanes::new();
                lists
                    .iter()
                    .enumerate()
                    .map(|(i, l)| {
                        // SAFETY: main checks AVX2 before it calls this.
                        unsafe { particle::<false, false>(d, i, l, &mut ln) };
                        let a: [T; 3] = std::array::from_fn(|k| ln.sacc[k].iter().sum::<T>());
                        let e: T = ln.sde.iter().sum();
                        [a[0] as f64, a[1] as f64, a[2] as f64, e as f64]
                    })
                    .collect()
            }

            /// Every particle's sums; the seconds it took and a checksum.
            pub fn run<const G: bool, const R: bool>(d: &Data, lists: &[Vec<u32>]) -> (f64, f64) {
                let mut ln = Lanes::new();
                let t0 = std::time::Instant::now();
                let mut sum = 0.0;
                for (i, l) in lists.iter().enumerate() {
                    // SAFETY: main checks AVX2 before it calls this.
                    sum += unsafe { particle::<G, R>(d, i, l, &mut ln) };
                }
                (t0.elapsed().as_secs_f64(), sum)
            }
        }
    };
}
model!(m64, f64);
model!(m32, f32);

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: pair_probe SCENARIO.toml (3D)");
        std::process::exit(2);
    };
    #[cfg(target_arch = "x86_64")]
    if !is_x86_feature_detected!("avx2") {
        eprintln!("pair_probe: this CPU has no AVX2");
        std::process::exit(1);
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        eprintln!("pair_probe: x86-64 only");
        std::process::exit(1);
    }
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool");
    let loaded = hugoniot::scenario::load(std::path::Path::new(&path)).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let mut sim = Simulation::<3>::new(&loaded).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    one.install(|| {
        for _ in 0..3 {
            let dt = sim.dt_stable;
            sim.advance(dt).expect("a stable step");
        }
    });
    let n = sim.len();
    let lists: Vec<Vec<u32>> = (0..n).map(|i| sim.sph.neighbors.of(i).to_vec()).collect();
    let pairs = lists.iter().map(Vec::len).sum::<usize>() as f64;
    println!(
        "{n} particles, {pairs:.0} pairs, {:.1} a particle",
        pairs / n as f64
    );
    let ns = |s: f64| s / pairs * 1e9;

    let mut rates = std::mem::take(&mut sim.sph.rates);
    for _ in 0..3 {
        let (t1, t2) = one.install(|| {
            let t0 = Instant::now();
            hugoniot::physics::kinematics::kinematics(
                &sim.sph.particles,
                &sim.sph.neighbors,
                &sim.sph.params,
                &mut rates,
            );
            let t1 = t0.elapsed().as_secs_f64();
            let t0 = Instant::now();
            hugoniot::physics::momentum_energy::momentum_energy(
                &sim.sph.particles,
                &sim.sph.neighbors,
                &sim.sph.params,
                &mut rates,
            );
            (t1, t0.elapsed().as_secs_f64())
        });
        println!(
            "real passes:   pass 1 {:5.2} ns/pair, pass 2 {:5.2} ns/pair",
            ns(t1),
            ns(t2)
        );
    }

    let p = &sim.sph.particles;
    let sigma = |i: usize| {
        let (s, pr) = (p.stress_dev[i], p.pressure[i]);
        [s[0] - pr, s[1] - pr, s[2] - pr, s[3], s[4], s[5]]
    };
    let l_half = [0.5, 0.5, 0.5, 0.001, 0.002, 0.003];
    let mut d64 = m64::Data {
        x: p.x[..n].to_vec(),
        v: p.v[..n].to_vec(),
        rec: (0..n)
            .map(|i| [p.h[i], p.sound_speed[i], p.rho[i], p.mass[i]])
            .collect(),
        s: (0..n).map(sigma).collect(),
        l: vec![l_half; n],
        rows: Vec::new(),
    };
    d64.rows = (0..n)
        .map(|i| {
            let mut r = [0.0; 24];
            r[..3].copy_from_slice(&d64.x[i]);
            r[3..6].copy_from_slice(&d64.v[i]);
            r[6..10].copy_from_slice(&d64.rec[i]);
            r[10..16].copy_from_slice(&d64.s[i]);
            r[16..22].copy_from_slice(&d64.l[i]);
            Row(r)
        })
        .collect();
    let d32 = m32::Data {
        x: d64.x.clone(),
        v: d64.v.iter().map(|v| v.map(|c| c as f32)).collect(),
        rec: d64.rec.iter().map(|r| r.map(|c| c as f32)).collect(),
        s: d64.s.iter().map(|r| r.map(|c| c as f32)).collect(),
        l: vec![l_half.map(|c| c as f32); n],
        rows: Vec::new(),
    };
    let folded: Vec<Vec<u32>> = lists
        .iter()
        .map(|l| l.iter().map(|&j| j % 256).collect())
        .collect();
    // What single precision does to the results: the f32 model's sums against the f64
    // model's, as root-mean-square differences over the root-mean-square values.
    {
        let (s64, s32) = (m64::sums(&d64, &lists), m32::sums(&d32, &lists));
        let rms =
            |f: &dyn Fn(usize) -> f64| ((0..n).map(|i| f(i) * f(i)).sum::<f64>() / n as f64).sqrt();
        let acc = |s: &[[f64; 4]], i: usize| (0..3).map(|k| s[i][k] * s[i][k]).sum::<f64>().sqrt();
        let dacc = |i: usize| {
            (0..3)
                .map(|k| (s64[i][k] - s32[i][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let (a, da) = (rms(&|i| acc(&s64, i)), rms(&dacc));
        let (e, de) = (rms(&|i| s64[i][3]), rms(&|i| s64[i][3] - s32[i][3]));
        println!(
            "single precision: the acceleration off by {:.1e} of its rms ({a:.3e} m/s^2), \
             the energy rate by {:.1e} of its rms ({e:.3e} W/kg)",
            da / a,
            de / e
        );
    }
    for _ in 0..3 {
        let (a64, c64) = m64::run::<false, false>(&d64, &lists);
        let (a32, c32) = m32::run::<false, false>(&d32, &lists);
        let (r64, _) = m64::run::<false, true>(&d64, &lists);
        let (g64, _) = m64::run::<true, false>(&d64, &lists);
        let (g32, _) = m32::run::<true, false>(&d32, &lists);
        let (gr64, _) = m64::run::<true, true>(&d64, &lists);
        let (gf64, _) = m64::run::<true, false>(&d64, &folded);
        let (p1_64, k64) = m64::run1(&d64, &lists);
        let (p1_32, k32) = m32::run1(&d32, &lists);
        println!(
            "pass 1 model: f64 {:5.2}, f32 {:5.2} ns/pair (x{:.2}; checksums {k64:.4e} {k32:.4e})",
            ns(p1_64),
            ns(p1_32),
            p1_64 / p1_32
        );
        println!(
            "pass 2 model: f64 {:5.2}, f32 {:5.2} (x{:.2}), f64 from rows {:5.2} ns/pair; \
             gather alone: f64 {:5.2}, f32 {:5.2}, rows {:5.2}, in the caches {:5.2} \
             (checksums {c64:.4e} {c32:.4e})",
            ns(a64),
            ns(a32),
            a64 / a32,
            ns(r64),
            ns(g64),
            ns(g32),
            ns(gr64),
            ns(gf64),
        );
    }
}
