//! Where objects are made and freed, counted: the hook of the test-only failure injector.
//!
//! Every object this layer makes goes through [`make`] (objects that go with their parent, such
//! as descriptor sets and a pool's command buffers, through [`before`] alone), and every object
//! freed on its own is reported to [`freed`] by its [`Destroy`](super::guard::Destroy). Armed on a
//! thread, a [`FailureInjector`] fails that thread's n-th creation with
//! `VK_ERROR_OUT_OF_DEVICE_MEMORY` before Vulkan is called, and counts what is made and freed by
//! kind, so that a test can run a constructor failing at every n and see what each error path
//! left behind (tests/cleanup.rs does, under the validation layer's leak check). Unarmed, which
//! is always outside that test, the hook costs one thread-local read per object made.

use std::cell::RefCell;
use std::collections::BTreeMap;

use ash::prelude::VkResult;
use ash::vk;

use super::{Check, VkError};

struct Armed {
    /// The creation (counted from 0 since arming) that fails; `None` only counts.
    fail_at: Option<u64>,
    attempts: u64,
    failed: Option<&'static str>,
    /// Objects made minus objects freed since arming, by kind.
    live: BTreeMap<vk::ObjectType, i64>,
}

thread_local! {
    static ARMED: RefCell<Option<Armed>> = const { RefCell::new(None) };
}

/// Called before each creation or allocation: the injected failure, when this is the one.
pub(super) fn before(call: &'static str) -> Result<(), VkError> {
    ARMED.with_borrow_mut(|armed| {
        let Some(a) = armed else { return Ok(()) };
        let this = a.attempts;
        a.attempts += 1;
        if a.fail_at == Some(this) {
            a.failed = Some(call);
            return Err(VkError { call, result: vk::Result::ERROR_OUT_OF_DEVICE_MEMORY });
        }
        Ok(())
    })
}

fn count(kind: vk::ObjectType, n: i64) {
    ARMED.with_borrow_mut(|armed| {
        if let Some(a) = armed {
            *a.live.entry(kind).or_default() += n;
        }
    });
}

/// `n` objects of `kind` were made, each to be freed on its own.
pub(super) fn made(kind: vk::ObjectType, n: usize) {
    count(kind, n as i64);
}

/// An object of `kind` was freed.
pub(super) fn freed(kind: vk::ObjectType) {
    count(kind, -1);
}

/// Makes one object through `create` (the Vulkan call named `call`), counted as its handle's kind.
pub(super) fn make<H: vk::Handle>(call: &'static str, create: impl FnOnce() -> VkResult<H>) -> Result<H, VkError> {
    before(call)?;
    let handle = create().check(call)?;
    made(H::TYPE, 1);
    Ok(handle)
}

/// Test-only (tests/cleanup.rs): arms the injector on this thread until dropped.
#[doc(hidden)]
pub struct FailureInjector(());

impl FailureInjector {
    /// Fails the `fail_at`-th creation from now (0-based) on this thread; `None` fails none and
    /// only counts, to learn how many creations a constructor makes.
    pub fn arm(fail_at: Option<u64>) -> Self {
        ARMED.set(Some(Armed { fail_at, attempts: 0, failed: None, live: BTreeMap::new() }));
        Self(())
    }

    /// The creations attempted since arming (the failed one included).
    pub fn attempts(&self) -> u64 {
        ARMED.with_borrow(|a| a.as_ref().map_or(0, |a| a.attempts))
    }

    /// The call that was made to fail, if the countdown reached it.
    pub fn failed(&self) -> Option<&'static str> {
        ARMED.with_borrow(|a| a.as_ref().and_then(|a| a.failed))
    }

    /// The kinds of which more objects were made than freed since arming, with the difference.
    pub fn live(&self) -> Vec<(String, i64)> {
        ARMED.with_borrow(|a| {
            let live = a.as_ref().map(|a| a.live.iter().filter(|(_, &n)| n != 0));
            live.into_iter().flatten().map(|(k, &n)| (format!("{k:?}"), n)).collect()
        })
    }
}

impl Drop for FailureInjector {
    fn drop(&mut self) {
        ARMED.set(None);
    }
}
