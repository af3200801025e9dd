//! The `host` binary: parses the command line and hands it to the library; the exit code
//! comes from how the command ended (see the README's "Exit codes").

use clap::Parser;

fn main() {
    let cli = vgpu_host::cli::Cli::parse();
    let code = match vgpu_host::cli::execute(cli) {
        Ok(outcome) => outcome.code(),
        Err(e) => {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            vgpu_host::errln!("host: {}", chain.join(": "));
            1
        }
    };
    std::process::exit(code);
}
