//! `edrill serve [DIR]`: the planner, a local web page over DIR's scenarios.

use anyhow::Result;
use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    long_about = "Serves the planner on 127.0.0.1: one page that opens a scenario of DIR (or \
                  starts one from `edrill new`'s questions), edits it as a form and as TOML \
                  text, draws the bore to drag, and keeps every check's verdict in view; and the \
                  JSON API under it (docs/PLANNER.md), each command answering what `edrill \
                  COMMAND --json` prints. Prints the URL to open, with its token; Ctrl-C stops \
                  it.",
    after_help = "Examples:\n  edrill serve\n  edrill serve crossings/ --port 8800"
)]
pub struct Args {
    /// The folder of scenario files to open and save (default: the current folder).
    pub dir: Option<PathBuf>,
    /// The port (default 8800; 0: any free port).
    #[arg(long, default_value_t = 8800)]
    pub port: u16,
    /// Listen on this address instead of 127.0.0.1 (reachable from other machines: the token
    /// is then the only guard, over plain HTTP).
    #[arg(long, value_name = "ADDRESS")]
    pub bind: Option<IpAddr>,
}

pub fn run(args: &Args) -> Result<()> {
    let ip = args.bind.unwrap_or(IpAddr::V4(Ipv4Addr::LOCALHOST));
    let mut config = edrill_serve::Config::loopback(
        args.dir.clone().unwrap_or_else(|| PathBuf::from(".")),
        args.port,
    );
    config.bind = SocketAddr::new(ip, args.port);
    if !ip.is_loopback() {
        eprintln!(
            "warning: --bind {ip}: the planner is reachable from other machines, over plain \
             HTTP, guarded by its token only"
        );
    }
    let dir = config.dir.display().to_string();
    edrill_serve::serve_until_interrupted(config, |server| {
        let mut out = std::io::stdout().lock();
        // The URL is the one line a script waits for: flushed at once.
        let _ = writeln!(out, "edrill planner on {dir}: open {}", server.url());
        let _ = writeln!(out, "(Ctrl-C stops it)");
        let _ = out.flush();
    })?;
    Ok(())
}
