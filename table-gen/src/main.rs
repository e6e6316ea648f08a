//! `table-gen`: make bluegrid's tables, print points, measure point sets.

fn main() -> std::process::ExitCode {
    table_gen::cli::main()
}
