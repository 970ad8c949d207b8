//! Records the git revision of the build (when built from a git checkout) as
//! `NREV_GIT_REVISION`, for the provenance stored with every study and run.

fn main() {
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/refs/heads");
    let revision = std::process::Command::new("git").args(["rev-parse", "--short=12", "HEAD"]).output();
    if let Ok(out) = revision {
        if out.status.success() {
            println!("cargo:rustc-env=NREV_GIT_REVISION={}", String::from_utf8_lossy(&out.stdout).trim());
        }
    }
}
