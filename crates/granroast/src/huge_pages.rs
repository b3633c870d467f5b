//! Transparent huge pages for the particle data, through glibc's malloc.
//!
//! The contact pass reads a dozen particle columns around the current particle while
//! the neighbor list and its history stream past, and the per-particle loops stream the
//! columns one after the other. A bed of 96 000 spheres holds about 60 MB of them: with
//! 4 KiB pages about 15 000 pages, many times what the TLB covers, so loads wait for
//! page walks; with 2 MiB pages 30 cover it. Under Linux's usual `madvise` setting of
//! transparent huge pages only memory the program asks for gets them, and glibc's
//! malloc (2.35 and later) asks for its heap and its large blocks when the tunable
//! `glibc.malloc.hugetlb=1` is set. Tunables are read when the program starts, so
//! [`restart_with_huge_pages`] sets it and starts the program again, once, before
//! anything else happens (the same process: same ID, arguments, standard streams).
//!
//! Measured (2026-12-21, Ice Lake Xeon, one thread, 12 paired rounds): the 95 832-sphere
//! benchmark bed's step 0.962 of the time (quartiles 0.947 and 0.992), the 10 648-sphere
//! bed's unchanged (0.998). Where memory lies never changes a value. Resident memory
//! grows a little (the 96k bed's by about 3 MB of 64 MB: the heap grows in 2 MiB steps).
//!
//! Not done when `GLIBC_TUNABLES` already names the tunable (so
//! `GLIBC_TUNABLES=glibc.malloc.hugetlb=0` keeps 4 KiB pages), under valgrind (which
//! would not follow the new start), or when the program cannot be started again (then
//! it goes on as it is).

/// Set `glibc.malloc.hugetlb=1` in `GLIBC_TUNABLES` and replace this process with a new
/// start of the program; returns only where that is not done (see the module).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub fn restart_with_huge_pages() {
    use std::os::unix::process::CommandExt;
    const TUNABLE: &str = "glibc.malloc.hugetlb";
    let current = match std::env::var_os("GLIBC_TUNABLES") {
        None => String::new(),
        Some(v) => match v.into_string() {
            Ok(s) => s,
            Err(_) => return,
        },
    };
    if current.contains(TUNABLE) || std::env::var_os("VALGRIND_LAUNCHER").is_some() {
        return;
    }
    let Ok(exe) = std::env::current_exe() else {
        return;
    };
    let value = if current.is_empty() {
        format!("{TUNABLE}=1")
    } else {
        format!("{current}:{TUNABLE}=1")
    };
    let mut args = std::env::args_os();
    let arg0 = args.next().unwrap_or_else(|| exe.clone().into_os_string());
    // `exec` returns only when the new start failed: go on in this process
    let _failed = std::process::Command::new(&exe)
        .arg0(arg0)
        .args(args)
        .env("GLIBC_TUNABLES", value)
        .exec();
}

/// Other systems: nothing to do.
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
pub fn restart_with_huge_pages() {}
