//! The sharding recipes of sweeps/README.md run as written, in a fresh directory: the Slurm job
//! array's script once per array task, the Kubernetes indexed job's command once per index, then
//! each recipe's merge into a directory that does not exist yet. The sweep is a small one under
//! the recipe's own file name, so that the commands are the README's, byte for byte, except for
//! the shared volume's root (`/shared`, `/results`), which becomes a temporary directory.
use std::path::{Path, PathBuf};
use std::process::Command;

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/README.md")).unwrap()
}

/// The text of the README section headed `heading`, up to the next heading.
fn section(text: &str, heading: &str) -> String {
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("no {heading} in the README"));
    let rest = &text[start + heading.len()..];
    let end = ["\n## ", "\n### "]
        .iter()
        .filter_map(|h| rest.find(h))
        .min()
        .unwrap_or(rest.len());
    rest[..end].to_owned()
}

/// The first fenced block of `section`.
fn fenced(section: &str) -> String {
    let open = section.find("```").unwrap();
    let body = &section[open..];
    let body = &body[body.find('\n').unwrap() + 1..];
    body[..body.find("```").unwrap()].to_owned()
}

/// The first `rally merge ...` command of `section`, inline (backticked) or on a line of its
/// own in a fenced block.
fn merge_command(section: &str) -> String {
    let at = section.find("rally merge").expect("a rally merge command");
    let cmd = &section[at..];
    let end = cmd.find(['`', '\n']).unwrap_or(cmd.len());
    cmd[..end].trim().to_owned()
}

/// A fresh working directory holding `scenarios/sweeps/particles.yaml`: a two-run sweep named
/// `particles` (oracle perception, 1.5 s runs) on a shipped scenario.
fn workdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rally-recipe-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("scenarios/sweeps")).unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oval-6ms-pf-oracle.yaml");
    std::fs::write(
        d.join("scenarios/sweeps/particles.yaml"),
        format!(
            "name: particles\nbase: {}\ngrid:\n  estimation.particle_filter.particles: [200, 400]\nseeds: 1\noverrides:\n  laps: null\n  duration_s: 1.5\n",
            base.display()
        ),
    )
    .unwrap();
    d
}

/// Runs `script` with bash in `dir`, the `rally` binary on the PATH and `env` set.
fn bash(dir: &Path, script: &str, env: &[(&str, String)]) -> String {
    let bin = Path::new(env!("CARGO_BIN_EXE_rally"))
        .parent()
        .unwrap()
        .to_owned();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut cmd = Command::new("bash");
    cmd.arg("-euc")
        .arg(script)
        .current_dir(dir)
        .env("PATH", path);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{script}\n{text}");
    text
}

/// The merged sweep has both runs and its tables.
fn assert_merged(dir: &Path) {
    for f in [
        "results.csv",
        "results.json",
        "table.md",
        "runs/r00000.json",
        "runs/r00001.json",
    ] {
        assert!(dir.join(f).exists(), "{} missing", dir.join(f).display());
    }
}

#[test]
fn the_slurm_recipe_runs_as_written() {
    // The real cluster run is sweeps/slurm/run-local.sh (in `.ci/run`); this checks the
    // README's submission against the job script without a cluster: each array task of the
    // `sbatch` line runs the script with the variables Slurm and `--export` set.
    let text = readme();
    let slurm = section(&text, "### Slurm job array");
    let root = workdir("slurm");
    let shared = root.join("shared");
    let submit = fenced(&slurm);
    let tasks: usize = submit
        .split_whitespace()
        .find_map(|w| w.strip_prefix("--array=0-"))
        .and_then(|n| n.parse::<usize>().ok())
        .expect("an --array=0-N option")
        + 1;
    let export = submit
        .split_whitespace()
        .find_map(|w| w.strip_prefix("--export=ALL,"))
        .expect("an --export=ALL,... option");
    let var = |name: &str| {
        export
            .split(',')
            .find_map(|kv| kv.strip_prefix(&format!("{name}=")))
            .unwrap_or_else(|| panic!("--export sets {name}"))
            .to_owned()
    };
    assert_eq!(
        var("SHARDS"),
        tasks.to_string(),
        "SHARDS is the array's size"
    );
    let results = var("RESULTS").replace("/shared/", &format!("{}/", shared.display()));
    let job = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        submit
            .split_whitespace()
            .last()
            .expect("the job script ends the command"),
    );
    assert!(job.exists(), "{} missing", job.display());
    for task in 0..tasks {
        bash(
            &root,
            &format!("bash {}", job.display()),
            &[
                ("SLURM_ARRAY_TASK_ID", task.to_string()),
                ("SLURM_CPUS_PER_TASK", "1".to_string()),
                ("SHARDS", var("SHARDS")),
                ("RESULTS", results.clone()),
            ],
        );
    }
    let merge = merge_command(&slurm).replace("/shared/", &format!("{}/", shared.display()));
    let out = bash(&root, &merge, &[]);
    assert!(out.contains("merged 2 runs"), "{out}");
    assert_merged(&shared.join("sweeps/particles"));
}

#[test]
fn the_kubernetes_recipe_runs_as_written() {
    let text = readme();
    let k8s = section(&text, "### Kubernetes indexed job");
    let root = workdir("k8s");
    let results = root.join("results");
    let job = fenced(&k8s);
    let completions: usize = job
        .lines()
        .find_map(|l| l.trim().strip_prefix("completions:"))
        .and_then(|n| n.trim().parse().ok())
        .expect("completions");
    // The container's command: the string after `"sh", "-c",`.
    let at = job.find("\"rally sweep").unwrap();
    let command = &job[at + 1..];
    let command = command[..command.find('"').unwrap()]
        .replace("/results/", &format!("{}/", results.display()));
    for index in 0..completions {
        bash(
            &root,
            &command,
            &[("JOB_COMPLETION_INDEX", index.to_string())],
        );
    }
    let merge = merge_command(&k8s).replace("/results/", &format!("{}/", results.display()));
    let out = bash(&root, &merge, &[]);
    assert!(out.contains("merged 2 runs"), "{out}");
    assert_merged(&results.join("particles"));
}
