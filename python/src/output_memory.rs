//! The memory of a kernel call's new outputs: one allocation, owned by a Python object that
//! every output array names as its base, and recycled for a later call once Python frees them.
//!
//! Why not numpy's allocator: it asks for transparent huge pages on large arrays, and with a
//! big page cache the first touch of each huge page stalls in direct compaction (1.5–3.7× the
//! bench). Without huge pages, memory fresh from the operating system still costs a page fault
//! and a zeroed page every 4 KiB. Outputs Python has freed keep their mapped pages here, so a
//! program calling the kernel batch after batch (the result of the previous batch dropped)
//! writes into warm memory, as with `out=`. Every entry is written by the kernel before Python
//! sees it, so neither fresh nor recycled memory is zero-filled by the call.

use std::sync::Mutex;

use pyo3::prelude::*;

/// Freed allocations kept for reuse, newest last: at most [`KEPT`], together at most
/// [`KEPT_BYTES`], so the memory held back is never more than what the program already had
/// live in recent results.
static FREED: Mutex<Vec<Vec<f64>>> = Mutex::new(Vec::new());
const KEPT: usize = 2;
const KEPT_BYTES: usize = 1 << 30;

/// An allocation of `len` words: a freed one of at least that length (and at most twice,
/// so a small call does not pin a large block), or a new one from the operating system
/// (`calloc`: zero pages mapped on first touch, no fill by the call).
pub fn take(len: usize) -> Vec<f64> {
    let mut freed = FREED.lock().unwrap_or_else(|e| e.into_inner());
    match freed
        .iter()
        .rposition(|w| (len..=2 * len.max(1)).contains(&w.len()))
    {
        Some(i) => {
            let mut words = freed.swap_remove(i);
            words.truncate(len);
            words
        }
        None => vec![0.0; len],
    }
}

fn give_back(words: Vec<f64>) {
    if words.capacity() == 0 || words.capacity() * size_of::<f64>() > KEPT_BYTES {
        return;
    }
    let mut freed = FREED.lock().unwrap_or_else(|e| e.into_inner());
    freed.push(words);
    let bytes =
        |f: &[Vec<f64>]| -> usize { f.iter().map(|w| w.capacity() * size_of::<f64>()).sum() };
    while freed.len() > KEPT || bytes(&freed) > KEPT_BYTES {
        freed.remove(0);
    }
}

/// The base object of a kernel call's new output arrays: they point into `words`, which is
/// never resized while it is owned here.
#[pyclass(module = "rollaxis", frozen)]
pub struct OutputMemory {
    words: Vec<f64>,
}

impl OutputMemory {
    pub fn new(words: Vec<f64>) -> Self {
        Self { words }
    }
}

impl Drop for OutputMemory {
    fn drop(&mut self) {
        give_back(std::mem::take(&mut self.words));
    }
}
