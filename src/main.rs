//! The `ashlar` command. Exit status: 0 success; 1 a user error (bad input, no device: a
//! [`ashlar::error::UserError`] anywhere in the error's chain) with a one-line message; 2 an
//! internal failure (a failed Vulkan call, a bug); 3 when validation was on and reported an error.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // Usage errors are user errors too: status 1 (clap's own default is 2); help and version
    // print and succeed.
    let args = match ashlar::app::cli::Args::try_parse() {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 1 } else { 0 });
        }
    };
    ashlar::set_verbose(args.verbose);
    let mut session = ashlar::app::session::Session::new(&args);
    // A panic is a bug in ashlar; it must still end in a message and a status, not a trace
    // alone (the default hook prints the location, which is what a bug report needs).
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| ashlar::app::run(&args, &mut session)));
    let mut code = match outcome {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            let chain: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            let status = ashlar::error::exit_status(&e);
            eprintln!("ashlar: {}{}", if status == 1 { "" } else { "internal error: " }, chain.join(": "));
            ExitCode::from(status)
        }
        Err(_) => {
            eprintln!("ashlar: internal error (a bug): see the panic message above");
            ExitCode::from(2)
        }
    };
    let errors = session.validation_errors();
    if errors > 0 {
        eprintln!("ashlar: the validation layer reported {errors} error(s)");
        code = ExitCode::from(3);
    }
    code
}
