fn main() {
    // One malloc arena for the whole process (glibc): the step loop allocates almost
    // nothing, so the threads do not contend, and buffers that worker threads grow no longer
    // leave freed memory behind in per-thread arenas (impact-3d on 2 threads: 1035 to
    // 963 B per particle).
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets an allocator parameter; called before any thread starts.
    unsafe {
        libc::mallopt(libc::M_ARENA_MAX, 1);
    }
    std::process::exit(hugoniot_cli::run(std::env::args_os().collect()));
}
