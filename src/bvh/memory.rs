//! Large build buffers on transparent huge pages. A 2 M-triangle build writes a few hundred MB
//! of fresh memory once (references, nodes, the wide tree); with 4 KiB pages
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

/// An empty vector of `U` in `v`'s allocation, so that its pages, already faulted in, are
/// reused: `T` and `U` must have the same alignment and the allocation hold a whole number of
/// `U`s.
pub fn recycle<T: Copy, U>(v: Vec<T>) -> Vec<U> {
    const { assert!(std::mem::align_of::<T>() == std::mem::align_of::<U>()) };
    let bytes = v.capacity() * std::mem::size_of::<T>();
    let size = std::mem::size_of::<U>();
    assert!(size > 0 && bytes % size == 0, "recycle: {bytes} bytes are not a whole number of {size}-byte values");
    let mut v = std::mem::ManuallyDrop::new(v);
    // SAFETY: the allocation came from a Vec with the same alignment and as many bytes as
    // `bytes / size` values of `U` take; the length is 0, so no `T` is read as a `U`, and `T` is
    // `Copy`, so leaving its values undropped loses nothing.
    unsafe { Vec::from_raw_parts(v.as_mut_ptr().cast::<U>(), 0, bytes / size) }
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
