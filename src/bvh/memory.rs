//! Large build buffers on transparent huge pages. A 2 M-triangle build writes a few hundred MB
//! of fresh memory once (references, nodes, reordered triangles, the wide tree); with 4 KiB pages
//! each first write is a page fault. On this project's virtual machines touching 256 MB took
//! about 200 ms with 4 KiB pages and 35 ms with 2 MiB ones. Embree's allocator does the same
//! (`hugepages=1`).

/// A vector with room for `n` elements whose pages the OS is asked to back with huge pages
/// (Linux `madvise(MADV_HUGEPAGE)`; elsewhere, or where refused, an ordinary vector).
pub fn vec_huge<T>(n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    advise_huge(v.as_mut_ptr() as usize, n * std::mem::size_of::<T>());
    v
}

#[cfg(target_os = "linux")]
fn advise_huge(start: usize, len: usize) {
    const HUGE: usize = 2 << 20;
    // Only whole 2 MiB pages inside the allocation can be huge: advise those.
    let lo = start.next_multiple_of(HUGE);
    let hi = (start + len) / HUGE * HUGE;
    if hi > lo {
        // SAFETY: [lo, hi) lies inside the vector's allocation; the advice changes no contents,
        // and a refusal (no THP support) leaves ordinary pages.
        unsafe { libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE) };
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_start: usize, _len: usize) {}
