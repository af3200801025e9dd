//! The `host` binary: parses the command line and hands it to the library; the exit code
//! comes from how the command ended (see the README's "Exit codes").

use clap::Parser;

fn main() {
    let cli = vgpu_host::cli::Cli::parse();
    let code = match vgpu_host::cli::execute(cli) {
        // A reader that went away (`host run | head`) stopped the run: a quiet exit, as
        // ripgrep's; `run.json` says `interrupted` and `--resume` finishes it.
        Ok(vgpu_host::suite::Outcome::Interrupted) if vgpu_host::out::any_closed() => 0,
        Ok(outcome) => outcome.code(),
        Err(e) => {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            vgpu_host::errln!("host: {}", chain.join(": "));
            if vgpu_host::suite::options::is_usage_error(&e) {
                2
            } else {
                1
            }
        }
    };
    std::process::exit(code);
}
