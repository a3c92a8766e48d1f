//! The commands' results on stdout. A reader that stops early (`dpwm data DIR | head -1`) closes
//! the pipe; the command then ends quietly with status 0, as Unix tools do, where `println!`
//! would panic. Only stdout: a closed pipe to the simulator's process stays an error.

use std::fmt;
use std::io::{ErrorKind, Write};

/// What writing to a closed stdout gives; `dpwm`'s `main` ends quietly on it.
#[derive(Debug)]
pub struct Closed;

impl fmt::Display for Closed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("stdout was closed by its reader")
    }
}

impl std::error::Error for Closed {}

/// One line on stdout ([`say!`](crate::say)).
pub fn line(text: fmt::Arguments) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() == ErrorKind::BrokenPipe => Err(Closed.into()),
        r => Ok(r?),
    }
}

/// `println!` for results: `Err(`[`Closed`]`)` instead of a panic once the reader has gone.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::stdout::line(format_args!($($arg)*))
    };
}
