//! The vector instruction set of the hot loops, picked once at run time: the project builds for
//! baseline x86-64, and the rollout and particle kernels are compiled a second and a third time
//! with AVX2 + FMA and with AVX-512 enabled, so that a portable binary still gets the CPU's
//! vector gathers. Every path computes the same bits: the kernels use only IEEE-exact operations
//! (fused multiply-adds only where the code asks for one with `mul_add`, which glibc's
//! correctly rounded `fmaf` computes where the set has no FMA), and Rust never contracts
//! `a * b + c` into a fused multiply-add on its own.

use std::sync::OnceLock;

/// The instruction sets the hot loops are compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VectorIsa {
    /// AVX-512 F and VL (with AVX2 and FMA).
    Avx512,
    /// AVX2 and FMA.
    Avx2,
    /// Whatever the build targets (SSE2 on x86-64).
    Baseline,
}

impl VectorIsa {
    /// The widest set this CPU has, or the one `RALLY_SIMD` (`avx512`, `avx2`, `baseline`)
    /// asks for when the CPU has it; decided once per process.
    pub fn current() -> VectorIsa {
        static CHOSEN: OnceLock<VectorIsa> = OnceLock::new();
        *CHOSEN.get_or_init(|| {
            let best = VectorIsa::detect();
            match std::env::var("RALLY_SIMD").as_deref() {
                Ok("baseline") => VectorIsa::Baseline,
                Ok("avx2") if best != VectorIsa::Baseline => VectorIsa::Avx2,
                _ => best,
            }
        })
    }

    /// The widest set this CPU has.
    pub fn detect() -> VectorIsa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return VectorIsa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return VectorIsa::Avx2;
            }
        }
        VectorIsa::Baseline
    }
}

/// A hot loop to compile once per instruction set. Implementations must mark `run`
/// `#[inline(always)]`: that is what puts the loop's code inside the function that enables the
/// instruction set (a closure would be compiled on its own, for the baseline). The same holds
/// for a closure inside the loop that the compiler does not inline, such as a large one handed
/// to `bool::then`: its body is compiled for the baseline, its fused multiply-adds become
/// library calls (7% of a vision run's time, once, in the single-track model's lanes), and its
/// loops stay scalar. Write such branches as `if`.
pub trait Kernel {
    /// What the loop returns.
    type Output;
    /// Runs the loop.
    fn run(self) -> Self::Output;
}

/// Runs `kernel` compiled for [`VectorIsa::current`].
#[inline(always)]
pub fn run<K: Kernel>(kernel: K) -> K::Output {
    run_on(VectorIsa::current(), kernel)
}

/// Runs `kernel` compiled for `isa` (tests compare the paths with this).
///
/// # Panics
/// When the CPU does not have `isa`.
#[inline(always)]
pub fn run_on<K: Kernel>(isa: VectorIsa, kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        match isa {
            VectorIsa::Avx512 => {
                assert_eq!(
                    VectorIsa::detect(),
                    VectorIsa::Avx512,
                    "this CPU has no AVX-512"
                );
                // SAFETY: the CPU was checked for the set just above.
                return unsafe { avx512(kernel) };
            }
            VectorIsa::Avx2 => {
                assert_ne!(
                    VectorIsa::detect(),
                    VectorIsa::Baseline,
                    "this CPU has no AVX2 and FMA"
                );
                // SAFETY: as above.
                return unsafe { avx2(kernel) };
            }
            VectorIsa::Baseline => {}
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    assert_eq!(isa, VectorIsa::Baseline, "vector sets are x86-64 only");
    kernel.run()
}

/// Every set this CPU can run, narrowest first.
pub fn available() -> Vec<VectorIsa> {
    match VectorIsa::detect() {
        VectorIsa::Avx512 => vec![VectorIsa::Baseline, VectorIsa::Avx2, VectorIsa::Avx512],
        VectorIsa::Avx2 => vec![VectorIsa::Baseline, VectorIsa::Avx2],
        VectorIsa::Baseline => vec![VectorIsa::Baseline],
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn avx512<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run()
}
