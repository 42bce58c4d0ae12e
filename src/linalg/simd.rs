//! Run-time choice between a portable build of a kernel and an AVX build of the
//! same source (`#[target_feature(enable = "avx")]`).
//!
//! The binary targets every x86-64 (SSE2), so the compiler vectorises two `f64`
//! at a time; where the CPU has AVX the kernels run a second build of the same
//! code, four at a time with three-operand instructions. Neither build uses fused
//! multiply-adds (Rust never contracts `a * b + c`), so both compute the same
//! operations in the same order: the same bits on any x86-64, and a run is as
//! reproducible across machines as it was with one build.

/// Whether the CPU has AVX (detected once, then cached by the standard library).
#[inline]
pub fn has_avx() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `dispatch!(portable(args..), avx_build)`: call `avx_build(args..)` (a
/// `#[target_feature(enable = "avx")]` wrapper around `portable`) where the CPU
/// has AVX, `portable(args..)` otherwise.
macro_rules! dispatch {
    ($portable:ident ( $($arg:expr),* $(,)? ), $avx:ident) => {{
        #[cfg(target_arch = "x86_64")]
        {
            if $crate::linalg::simd::has_avx() {
                // SAFETY: the CPU has AVX, checked just above.
                unsafe { $avx($($arg),*) }
            } else {
                $portable($($arg),*)
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            $portable($($arg),*)
        }
    }};
}
pub(crate) use dispatch;
