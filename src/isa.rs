//! The processor's instruction set, chosen at run time for the part writer's widest loops.
//!
//! The release binary is built for the x86-64 baseline (SSE2), so that it runs on any x86-64
//! processor, a cluster's older nodes included. A few loops that the compiler vectorises are
//! compiled twice, for the baseline and for x86-64-v3 (AVX2 and the rest of the
//! processors since 2013–2015), and the second runs where the processor has those features.
//! The results are the same bit for bit: integer and comparison operations only (tested).
//!
//! Which loops: the float pages' statistics (`FloatValues::stage`: eight lanes of minimum,
//! maximum and NaN, four to a register with AVX2 where SSE2 holds two) and their byte-stream
//! split (`split_streams`: the 8×8 byte transposes, on four 64-bit words at a time). With every
//! column, one thread, 300,000 cases of bench_1m, 10 runs of each binary in turn: 4.0 and
//! 4.4 % less CPU (paired medians) than with the baseline code alone; compiling the whole crate
//! for x86-64-v3 instead (`-C target-cpu`, which would not run on an older processor) gave
//! 5.9 %. Measured and not kept: the analysis (`analysis::analyze_into` with its dynamics and
//! eigenvalues) compiled the same way, 0.5 % (within the noise), and the record tile's gather
//! (no gain).
//!
//! `STABSWEEP_ISA=baseline` in the environment keeps the baseline code (for comparisons).

/// Whether the x86-64-v3 versions run: the processor has the features and `STABSWEEP_ISA`
/// does not ask for the baseline. Decided once per process.
#[inline]
pub fn x86_64_v3() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        static V3: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *V3.get_or_init(|| {
            std::env::var_os("STABSWEEP_ISA").is_none_or(|v| v != "baseline")
                && std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
                && std::arch::is_x86_feature_detected!("bmi1")
                && std::arch::is_x86_feature_detected!("bmi2")
                && std::arch::is_x86_feature_detected!("lzcnt")
                && std::arch::is_x86_feature_detected!("movbe")
                && std::arch::is_x86_feature_detected!("f16c")
                && std::arch::is_x86_feature_detected!("popcnt")
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}
