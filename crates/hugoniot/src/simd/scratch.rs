//! Per-thread scratch buffers for the pair loops, kept between loops.
//!
//! A rayon loop calls its `for_each_init` once per piece of work it splits off, and a loop
//! over a small case on 2 threads splits into many pieces: the lanes of pass 2 (24 KB in
//! 3D) were allocated and zeroed for every piece. `Pooled::take` hands out the buffer this
//! thread used last instead, and its drop gives it back.

use std::any::Any;
use std::cell::RefCell;
use std::ops::{Deref, DerefMut};

thread_local! {
    static STORE: RefCell<Vec<Box<dyn Any>>> = const { RefCell::new(Vec::new()) };
}

/// A boxed buffer of this thread's store (see the module documentation).
pub struct Pooled<T: 'static> {
    inner: Option<Box<T>>,
}

impl<T: 'static> Pooled<T> {
    /// This thread's last buffer of type T, or `make()` when it has none. The buffer holds
    /// what its last user left: the caller sets what it reads before writing.
    pub fn take(make: impl FnOnce() -> Box<T>) -> Self {
        let found = STORE.with(|s| {
            let mut s = s.borrow_mut();
            let k = s.iter().position(|b| b.is::<T>())?;
            s.swap_remove(k).downcast::<T>().ok()
        });
        Pooled {
            inner: Some(found.unwrap_or_else(make)),
        }
    }
}

impl<T: 'static> Drop for Pooled<T> {
    fn drop(&mut self) {
        if let Some(b) = self.inner.take() {
            // (During thread teardown the store may be gone: the buffer is then freed.)
            let _ = STORE.try_with(|s| s.borrow_mut().push(b));
        }
    }
}

impl<T: 'static> Deref for Pooled<T> {
    type Target = T;
    fn deref(&self) -> &T {
        self.inner
            .as_deref()
            .expect("a pooled buffer is present until drop")
    }
}

impl<T: 'static> DerefMut for Pooled<T> {
    fn deref_mut(&mut self) -> &mut T {
        self.inner
            .as_deref_mut()
            .expect("a pooled buffer is present until drop")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_buffer_is_reused_on_its_thread() {
        let first = {
            let mut a = Pooled::take(|| Box::new([0u8; 64]));
            a[0] = 7;
            &*a as *const [u8; 64]
        };
        let b = Pooled::take(|| Box::new([0u8; 64]));
        assert_eq!(&*b as *const [u8; 64], first);
        assert_eq!(b[0], 7, "the buffer comes back as it was left");
        // Another type gets its own buffer.
        let c = Pooled::take(|| Box::new([1u16; 8]));
        assert_eq!(c[0], 1);
    }
}
