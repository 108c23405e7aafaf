//! The FFI to Debian's liblcm (`liblcm-dev`): the only `unsafe` code of phd.
//!
//! Why our own FFI rather than the `lcm` crate (0.2.0): that crate takes the
//! provider URL only from `LCM_DEFAULT_URL` (process-global, so tests that run
//! in parallel would race), hands callbacks no channel name, drops messages
//! it cannot decode without telling anyone (the executor must count them),
//! and has no event-log API. The C API is small, so this module declares the
//! few functions we need (lcm.h, eventlog.h of liblcm 1.3.1) and wraps each
//! pointer in a type that owns it. Everything unsafe stays in this file.
#![allow(unsafe_code)] // FFI to liblcm: raw pointers and C callbacks.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr::NonNull;

#[repr(C)]
struct LcmT {
    _opaque: [u8; 0],
}

#[repr(C)]
struct LcmSubscriptionT {
    _opaque: [u8; 0],
}

/// lcm.h `lcm_recv_buf_t`.
#[repr(C)]
#[allow(dead_code)] // mirrors the C struct; not every field is read
struct LcmRecvBufT {
    data: *mut c_void,
    data_size: u32,
    recv_utime: i64,
    lcm: *mut LcmT,
}

type LcmMsgHandlerT = Option<
    unsafe extern "C" fn(rbuf: *const LcmRecvBufT, channel: *const c_char, user: *mut c_void),
>;

/// eventlog.h `lcm_eventlog_t`.
#[repr(C)]
#[allow(dead_code)] // mirrors the C struct; only liblcm reads it
struct LcmEventlogT {
    f: *mut c_void,
    eventcount: i64,
}

/// eventlog.h `lcm_eventlog_event_t`.
#[repr(C)]
struct LcmEventlogEventT {
    eventnum: i64,
    timestamp: i64,
    channellen: i32,
    datalen: i32,
    channel: *mut c_char,
    data: *mut c_void,
}

#[link(name = "lcm")]
extern "C" {
    fn lcm_create(provider: *const c_char) -> *mut LcmT;
    fn lcm_destroy(lcm: *mut LcmT);
    fn lcm_get_fileno(lcm: *mut LcmT) -> c_int;
    fn lcm_subscribe(
        lcm: *mut LcmT,
        channel: *const c_char,
        handler: LcmMsgHandlerT,
        userdata: *mut c_void,
    ) -> *mut LcmSubscriptionT;
    fn lcm_unsubscribe(lcm: *mut LcmT, handler: *mut LcmSubscriptionT) -> c_int;
    fn lcm_publish(lcm: *mut LcmT, channel: *const c_char, data: *const c_void, len: u32) -> c_int;
    fn lcm_handle_timeout(lcm: *mut LcmT, timeout_millis: c_int) -> c_int;

    fn lcm_eventlog_create(path: *const c_char, mode: *const c_char) -> *mut LcmEventlogT;
    fn lcm_eventlog_read_next_event(eventlog: *mut LcmEventlogT) -> *mut LcmEventlogEventT;
    fn lcm_eventlog_free_event(event: *mut LcmEventlogEventT);
    fn lcm_eventlog_write_event(
        eventlog: *mut LcmEventlogT,
        event: *mut LcmEventlogEventT,
    ) -> c_int;
    fn lcm_eventlog_destroy(eventlog: *mut LcmEventlogT);
}

/// One message as liblcm delivered it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Received {
    pub channel: String,
    pub data: Vec<u8>,
    /// When liblcm received it (microseconds since the epoch).
    pub recv_utime: i64,
}

/// Where the C callback puts what it receives; one per kind of subscriber.
#[derive(Debug, Default)]
pub struct Inbox {
    pub queue: RefCell<VecDeque<Received>>,
}

/// liblcm calls this from inside `lcm_handle_timeout`, on our thread.
unsafe extern "C" fn on_message(
    rbuf: *const LcmRecvBufT,
    channel: *const c_char,
    user: *mut c_void,
) {
    // SAFETY: liblcm passes a valid buffer and NUL-terminated channel for the
    // duration of the call; `user` is the `Inbox` that `subscribe` registered,
    // which the owning `RawLcm` keeps alive until after `lcm_destroy`.
    let (rbuf, channel, inbox) =
        unsafe { (&*rbuf, CStr::from_ptr(channel), &*(user as *const Inbox)) };
    let data = if rbuf.data_size == 0 || rbuf.data.is_null() {
        Vec::new()
    } else {
        // SAFETY: `data` points to `data_size` readable bytes (lcm.h).
        unsafe { std::slice::from_raw_parts(rbuf.data as *const u8, rbuf.data_size as usize) }
            .to_vec()
    };
    // `handle_timeout` holds no borrow while liblcm runs, so this never fails;
    // if it ever did, dropping the message is better than unwinding into C.
    if let Ok(mut queue) = inbox.queue.try_borrow_mut() {
        queue.push_back(Received {
            channel: channel.to_string_lossy().into_owned(),
            data,
            recv_utime: rbuf.recv_utime,
        });
    }
}

/// An owned `lcm_t`. Not `Send`: liblcm's handle must stay on one thread
/// here, since the callbacks write to `RefCell`s.
#[derive(Debug)]
pub struct RawLcm {
    lcm: NonNull<LcmT>,
}

/// An owned subscription handle (freed by `unsubscribe` or `lcm_destroy`).
#[derive(Debug)]
pub struct RawSubscription(NonNull<LcmSubscriptionT>);

impl RawLcm {
    /// `lcm_create(url)`; `None` when liblcm refuses the URL.
    pub fn create(url: &CStr) -> Option<Self> {
        // SAFETY: `url` is a valid C string; liblcm copies what it keeps.
        let lcm = unsafe { lcm_create(url.as_ptr()) };
        NonNull::new(lcm).map(|lcm| RawLcm { lcm })
    }

    pub fn fileno(&self) -> c_int {
        // SAFETY: `self.lcm` is a live handle.
        unsafe { lcm_get_fileno(self.lcm.as_ptr()) }
    }

    /// Queues every message on channels matching `pattern` (a regex) into
    /// `inbox`. The caller must keep `inbox` at a fixed address, alive until
    /// this `RawLcm` is dropped (the `Bus` boxes it and drops it after).
    pub fn subscribe(&mut self, pattern: &CStr, inbox: &Inbox) -> Option<RawSubscription> {
        let user = inbox as *const Inbox as *mut c_void;
        // SAFETY: live handle, valid C string, a handler of the right type,
        // and `user` outlives the subscription (see above).
        let sub =
            unsafe { lcm_subscribe(self.lcm.as_ptr(), pattern.as_ptr(), Some(on_message), user) };
        NonNull::new(sub).map(RawSubscription)
    }

    pub fn unsubscribe(&mut self, sub: RawSubscription) -> c_int {
        // SAFETY: `sub` came from `subscribe` on this handle and is consumed.
        unsafe { lcm_unsubscribe(self.lcm.as_ptr(), sub.0.as_ptr()) }
    }

    pub fn publish(&self, channel: &CStr, data: &[u8]) -> c_int {
        let Ok(len) = u32::try_from(data.len()) else {
            return -1;
        };
        // SAFETY: live handle, valid C string, `data` readable for `len` bytes.
        unsafe {
            lcm_publish(
                self.lcm.as_ptr(),
                channel.as_ptr(),
                data.as_ptr().cast(),
                len,
            )
        }
    }

    /// `lcm_handle_timeout`: >0 handled a message, 0 timed out, <0 error.
    /// The caller must hold no borrow of any subscribed `Inbox`.
    pub fn handle_timeout(&mut self, timeout_ms: c_int) -> c_int {
        // SAFETY: live handle; callbacks run on this thread during the call.
        unsafe { lcm_handle_timeout(self.lcm.as_ptr(), timeout_ms) }
    }
}

impl Drop for RawLcm {
    fn drop(&mut self) {
        // SAFETY: we own the handle; this also frees its subscriptions.
        unsafe { lcm_destroy(self.lcm.as_ptr()) }
    }
}

/// One event of an LCM event log, copied out of liblcm's buffers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogEvent {
    pub event_number: i64,
    pub timestamp_us: i64,
    pub channel: String,
    pub data: Vec<u8>,
}

/// An owned `lcm_eventlog_t` (a log file opened for reading or writing).
#[derive(Debug)]
pub struct RawEventLog {
    log: NonNull<LcmEventlogT>,
}

impl RawEventLog {
    /// `lcm_eventlog_create(path, mode)`, mode "r", "w" or "a".
    pub fn open(path: &CStr, mode: &CStr) -> Option<Self> {
        // SAFETY: valid C strings.
        let log = unsafe { lcm_eventlog_create(path.as_ptr(), mode.as_ptr()) };
        NonNull::new(log).map(|log| RawEventLog { log })
    }

    /// The next event, or `None` at the end of the log (or a torn last event).
    pub fn read_next(&mut self) -> Option<LogEvent> {
        // SAFETY: live log opened for reading.
        let event = NonNull::new(unsafe { lcm_eventlog_read_next_event(self.log.as_ptr()) })?;
        // SAFETY: liblcm returns a fully initialised event whose `channel`
        // holds `channellen` bytes and `data` holds `datalen` bytes.
        let copied = unsafe {
            let e = event.as_ref();
            let channel =
                std::slice::from_raw_parts(e.channel as *const u8, e.channellen.max(0) as usize);
            let data = if e.datalen > 0 {
                std::slice::from_raw_parts(e.data as *const u8, e.datalen as usize).to_vec()
            } else {
                Vec::new()
            };
            LogEvent {
                event_number: e.eventnum,
                timestamp_us: e.timestamp,
                channel: String::from_utf8_lossy(channel).into_owned(),
                data,
            }
        };
        // SAFETY: the event came from `lcm_eventlog_read_next_event`.
        unsafe { lcm_eventlog_free_event(event.as_ptr()) };
        Some(copied)
    }

    /// Appends one event; 0 on success.
    pub fn write(&mut self, timestamp_us: i64, channel: &CStr, data: &[u8]) -> c_int {
        let (Ok(channellen), Ok(datalen)) = (
            i32::try_from(channel.to_bytes().len()),
            i32::try_from(data.len()),
        ) else {
            return -1;
        };
        let mut event = LcmEventlogEventT {
            eventnum: 0,
            timestamp: timestamp_us,
            channellen,
            datalen,
            channel: channel.as_ptr() as *mut c_char,
            data: data.as_ptr() as *mut c_void,
        };
        // SAFETY: live log opened for writing; liblcm only reads the event's
        // buffers, which live for the duration of the call.
        unsafe { lcm_eventlog_write_event(self.log.as_ptr(), &mut event) }
    }
}

impl Drop for RawEventLog {
    fn drop(&mut self) {
        // SAFETY: we own the log; this flushes and closes the file.
        unsafe { lcm_eventlog_destroy(self.log.as_ptr()) }
    }
}
