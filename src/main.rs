//! Thin entry point: parse the command line, run, map the result to an exit code.

use std::process::ExitCode;

fn main() -> ExitCode {
    tune_allocator();
    stabsweep::cli::main()
}

/// glibc's allocator for this program's pattern: the Parquet writer's page buffers (about
/// 128 KiB a column, made anew for every column of every row group) and the summaries' large
/// frames. By default glibc maps every block of 128 KiB or more freshly and returns freed
/// memory above 128 KiB to the kernel, so those buffers page-faulted again each time. With a
/// 32 MiB mapping threshold and a 256 MiB trim threshold they are reused. Measured side by
/// side (2026-12-18, c44937c): 300,000 cases with every column on one thread 3.41 s of CPU
/// against 3.75 s; on two cores the system time of bench_1m 0.58 s against 1.08 s (all
/// columns) and 0.21 s against 0.29 s (default), of the summaries 2.5 s against 3.1 s, with
/// the wall times within the noise; peak RSS 142 against 139 MiB (default columns), 163
/// against 148 MiB (all), the summaries' unchanged (0.66–0.76 GiB). A `GLIBC_TUNABLES`
/// setting for malloc takes precedence.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn tune_allocator() {
    if std::env::var("GLIBC_TUNABLES").is_ok_and(|t| t.contains("malloc")) {
        return;
    }
    // SAFETY: mallopt only sets two of the allocator's parameters; it is called first thing
    // in main, before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn tune_allocator() {}
