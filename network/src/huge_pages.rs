//! Large grids backed by transparent huge pages where the kernel offers them on request.
//!
//! The flood's state grid and bitset ([`watershed`](crate::watershed)) are read at scattered
//! places all over the volume: at 512³ a voxel's 3 × 3 × 3
//! neighbourhood spans three 1 MiB-apart planes, each on its own 4 KiB page, so most reads
//! miss the TLB too. With 2 MiB pages the same grids take 512 × fewer TLB entries. Linux
//! backs an anonymous mapping with huge pages only when asked (`madvise(MADV_HUGEPAGE)`)
//! unless its `transparent_hugepage` setting is `always`; this asks, before the vector is
//! first written, so its pages are faulted in huge. The advice changes no value: a vector
//! from [`with_huge_capacity`] is an ordinary empty `Vec` with that capacity.

/// Regions smaller than this are left alone (a huge page is 2 MiB; the advice covers only the
/// whole huge pages inside the allocation).
const HUGE_PAGE: usize = 2 << 20;

/// An empty vector with capacity for `len` elements whose memory the kernel is asked to back
/// with huge pages (on Linux; elsewhere, or if the kernel declines, ordinary pages).
pub(crate) fn with_huge_capacity<T>(len: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(len);
    let bytes = len * std::mem::size_of::<T>();
    if bytes >= 2 * HUGE_PAGE {
        advise_huge(v.as_mut_ptr() as usize, bytes);
    }
    v
}

/// Asks for huge pages on the whole 2 MiB-aligned pages inside `[start, start + bytes)`.
#[cfg(target_os = "linux")]
fn advise_huge(start: usize, bytes: usize) {
    /// `MADV_HUGEPAGE` of `<sys/mman.h>` on Linux.
    const MADV_HUGEPAGE: i32 = 14;
    extern "C" {
        fn madvise(addr: *mut std::ffi::c_void, len: usize, advice: i32) -> i32;
    }
    let first = start.next_multiple_of(HUGE_PAGE);
    let end = (start + bytes) / HUGE_PAGE * HUGE_PAGE;
    if end > first {
        // SAFETY: the range lies inside an allocation this process owns; MADV_HUGEPAGE is
        // advice about how to back it and changes neither its contents nor its validity.
        // A failure (e.g. a kernel without transparent huge pages) leaves ordinary pages.
        unsafe {
            madvise(first as *mut std::ffi::c_void, end - first, MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_start: usize, _bytes: usize) {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_huge_capacity_vector_is_an_ordinary_empty_vector() {
        for len in [0usize, 10, 3 << 20] {
            let mut v: Vec<u32> = with_huge_capacity(len);
            assert!(v.is_empty() && v.capacity() >= len);
            v.resize(len, 7);
            assert!(v.iter().all(|&x| x == 7));
        }
    }
}
