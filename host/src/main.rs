//! The `host` binary: parses the command line and hands it to the library.
//!
//! Exit codes: 0 success (a run that finished, whatever its rows say), 1 an error that stopped
//! the command, 2 a usage error.

use clap::Parser;

fn main() {
    let cli = vgpu_host::cli::Cli::parse();
    if let Err(e) = vgpu_host::cli::execute(cli) {
        let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
        eprintln!("host: {}", chain.join(": "));
        std::process::exit(1);
    }
}
