//! `eom serve [--port P] [MODEL…]`: a local web server and one page — the model editor
//! with its diagnostics at their lines, the derivation step by step by each method with
//! the verdict, a simulation with sliders, and the animation.
//!
//! Every asset is served from the binary ([`assets`]). Each derivation or simulation runs
//! in a child process (`eom serve-worker`) with a memory limit and a processor-time limit,
//! and is killed after a wall-clock timeout; a request body, a model and a simulation are
//! bounded; a page (client) runs one job of each kind at a time, and the server at most
//! [`MAX_WORKERS`] children at once. Every bound hit is a clear error in the answer.

mod assets;
mod html;
pub mod worker;

use std::collections::BTreeSet;
use std::io::{Read, Write};
use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use clap::Args;
use serde_json::{Value, json};

use crate::Failure;

#[derive(Args, Debug)]
pub struct ServeArgs {
    /// The port to listen on (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8421)]
    pub port: u16,
    /// The address to listen on. The page runs derivations for whoever reaches it: keep
    /// it on the loopback unless you mean it.
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: IpAddr,
    /// Wall-clock limit of one derivation or simulation, seconds.
    #[arg(long, default_value_t = 20)]
    pub timeout: u64,
    /// Memory limit of one derivation or simulation, MiB.
    #[arg(long, default_value_t = 1024)]
    pub memory_mb: u64,
    /// Model files to offer in the editor (by default the paper's models and two others,
    /// built in).
    pub models: Vec<PathBuf>,
}

/// Largest request body, bytes.
pub const MAX_BODY: usize = 256 * 1024;
/// Largest model text, bytes.
pub const MAX_MODEL: usize = 128 * 1024;
/// Largest answer of a worker, bytes.
const MAX_ANSWER: u64 = 32 << 20;
/// Most workers running at once.
pub const MAX_WORKERS: usize = 2;
/// Threads answering requests.
const THREADS: usize = 8;

struct State {
    models: Vec<(String, String)>,
    port: u16,
    bind: IpAddr,
    timeout: Duration,
    memory_mb: u64,
    /// (client, job) pairs running now.
    busy: Mutex<BTreeSet<(String, String)>>,
    workers: AtomicUsize,
}

pub fn run(args: ServeArgs) -> Result<(), Failure> {
    let mut models = Vec::new();
    for path in &args.models {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::Usage(format!("{}: {e}", path.display())))?;
        if text.len() > MAX_MODEL {
            return Err(Failure::Usage(format!(
                "{}: {} bytes, more than the {MAX_MODEL} the page takes",
                path.display(),
                text.len()
            )));
        }
        let name =
            path.file_name().map_or("model.toml".into(), |n| n.to_string_lossy().into_owned());
        models.push((name, text));
    }
    if models.is_empty() {
        models = assets::EXAMPLES.iter().map(|(n, t)| (n.to_string(), t.to_string())).collect();
    }
    if args.timeout == 0 || args.memory_mb < 64 {
        return Err(Failure::Usage(
            "--timeout must be at least 1 s and --memory-mb at least 64".into(),
        ));
    }
    let server = tiny_http::Server::http(SocketAddr::new(args.bind, args.port))
        .map_err(|e| Failure::Run(format!("cannot listen on {}:{}: {e}", args.bind, args.port)))?;
    let port = server.server_addr().to_ip().map_or(args.port, |a| a.port());
    let shown =
        if args.bind.is_ipv6() { format!("[{}]", args.bind) } else { args.bind.to_string() };
    println!("eom serve: http://{shown}:{port}/ (Ctrl-C stops it)");
    let _ = std::io::stdout().flush();
    let state = Arc::new(State {
        models,
        port,
        bind: args.bind,
        timeout: Duration::from_secs(args.timeout),
        memory_mb: args.memory_mb,
        busy: Mutex::new(BTreeSet::new()),
        workers: AtomicUsize::new(0),
    });
    let server = Arc::new(server);
    let threads: Vec<_> = (0..THREADS)
        .map(|_| {
            let (server, state) = (Arc::clone(&server), Arc::clone(&state));
            std::thread::spawn(move || {
                while let Ok(request) = server.recv() {
                    handle(&state, request);
                }
            })
        })
        .collect();
    for t in threads {
        let _ = t.join();
    }
    Ok(())
}

/// An answer: status, content type, body.
struct Answer {
    status: u16,
    mime: &'static str,
    body: Vec<u8>,
}

impl Answer {
    fn json(status: u16, v: &Value) -> Answer {
        Answer { status, mime: "application/json", body: v.to_string().into_bytes() }
    }
    fn error(status: u16, message: &str) -> Answer {
        Answer::json(status, &json!({ "ok": false, "error": message }))
    }
}

fn header(request: &tiny_http::Request, name: &'static str) -> Option<String> {
    request.headers().iter().find(|h| h.field.equiv(name)).map(|h| h.value.as_str().to_string())
}

fn handle(state: &State, mut request: tiny_http::Request) {
    let answer = answer(state, &mut request);
    let mut response = tiny_http::Response::from_data(answer.body).with_status_code(answer.status);
    let headers = [
        ("Content-Type", answer.mime),
        ("Cache-Control", "no-store"),
        ("X-Content-Type-Options", "nosniff"),
        (
            "Content-Security-Policy",
            "default-src 'self'; img-src 'self' blob: data:; style-src 'self' 'unsafe-inline'; connect-src 'self'; frame-ancestors 'none'",
        ),
    ];
    for (k, v) in headers {
        if let Ok(h) = tiny_http::Header::from_bytes(k.as_bytes(), v.as_bytes()) {
            response.add_header(h);
        }
    }
    let _ = request.respond(response);
}

fn answer(state: &State, request: &mut tiny_http::Request) -> Answer {
    let host = header(request, "Host").unwrap_or_default();
    if !host_allowed(&host, state.port, state.bind) {
        return Answer::error(403, "this server answers only to its own address");
    }
    let path = request.url().split('?').next().unwrap_or("/").to_string();
    match (request.method(), path.as_str()) {
        (tiny_http::Method::Get, "/api/models") => {
            let models: Vec<Value> =
                state.models.iter().map(|(n, t)| json!({ "name": n, "text": t })).collect();
            Answer::json(
                200,
                &json!({ "ok": true, "models": models, "max_model": MAX_MODEL, "max_t_end": worker::MAX_T_END }),
            )
        }
        (tiny_http::Method::Get, p) => match assets::find(p) {
            Some(a) => Answer { status: 200, mime: a.mime, body: a.body.to_vec() },
            None => Answer::error(404, &format!("no such page: {p}")),
        },
        (tiny_http::Method::Post, "/api/derive") => job(state, request, "derive"),
        (tiny_http::Method::Post, "/api/simulate") => job(state, request, "simulate"),
        _ => Answer::error(405, "only GET of the page and POST of /api/derive, /api/simulate"),
    }
}

/// Whether a request's `Host` names this server: its own address, so that a page elsewhere
/// cannot reach it by a name that resolves here (DNS rebinding). Listening on every
/// address, any IP literal is this server (rebinding needs a name).
fn host_allowed(host: &str, port: u16, bind: IpAddr) -> bool {
    let allowed = [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
        format!("{bind}:{port}"),
        format!("[{bind}]:{port}"),
    ];
    let literal = || {
        let name = host.rsplit_once(':').map_or(host, |(h, _)| h);
        name.trim_start_matches('[').trim_end_matches(']').parse::<IpAddr>().is_ok()
    };
    allowed.iter().any(|a| a == host) || (bind.is_unspecified() && literal())
}

/// Reads a JSON request for `kind`, checks its bounds and runs it in a worker.
fn job(state: &State, request: &mut tiny_http::Request, kind: &str) -> Answer {
    // A JSON body needs a CORS preflight from another origin, which this server never
    // grants: only its own page can start jobs.
    let json_body =
        header(request, "Content-Type").is_some_and(|c| c.starts_with("application/json"));
    if !json_body {
        return Answer::error(415, "the request must be JSON (Content-Type: application/json)");
    }
    if request.body_length().is_some_and(|n| n > MAX_BODY) {
        return Answer::error(413, &format!("the request is larger than {MAX_BODY} bytes"));
    }
    let mut body = Vec::new();
    if request.as_reader().take(MAX_BODY as u64 + 1).read_to_end(&mut body).is_err() {
        return Answer::error(400, "the request could not be read");
    }
    if body.len() > MAX_BODY {
        return Answer::error(413, &format!("the request is larger than {MAX_BODY} bytes"));
    }
    let mut v: Value = match serde_json::from_slice(&body) {
        Ok(v) => v,
        Err(e) => return Answer::error(400, &format!("the request is not JSON: {e}")),
    };
    let Some(text) = v["text"].as_str() else {
        return Answer::error(400, "the request has no model text");
    };
    if text.len() > MAX_MODEL {
        return Answer::error(
            413,
            &format!(
                "the model is {} bytes, more than the {MAX_MODEL} the server takes",
                text.len()
            ),
        );
    }
    if v["compare"]["text"].as_str().is_some_and(|t| t.len() > MAX_MODEL) {
        return Answer::error(413, &format!("the compared model is more than {MAX_MODEL} bytes"));
    }
    let client = header(request, "X-Eom-Client")
        .filter(|c| !c.is_empty() && c.len() <= 64)
        .unwrap_or_else(|| request.remote_addr().map_or("?".into(), |a| a.ip().to_string()));
    let key = (client, kind.to_string());
    {
        let Ok(mut busy) = state.busy.lock() else {
            return Answer::error(500, "the server's state is poisoned");
        };
        if !busy.insert(key.clone()) {
            return Answer::error(
                429,
                &format!("a {kind} job of this page is still running: one at a time"),
            );
        }
    }
    let answer = if state.workers.fetch_add(1, Ordering::SeqCst) >= MAX_WORKERS {
        Answer::error(503, &format!("the server is busy ({MAX_WORKERS} jobs running); try again"))
    } else {
        v["job"] = json!(kind);
        let started = Instant::now();
        match run_worker(state, &v) {
            Ok(mut answer) => {
                answer["elapsed_ms"] = json!(started.elapsed().as_millis() as u64);
                Answer::json(200, &answer)
            }
            Err(message) => Answer::error(422, &message),
        }
    };
    state.workers.fetch_sub(1, Ordering::SeqCst);
    if let Ok(mut busy) = state.busy.lock() {
        busy.remove(&key);
    }
    answer
}

/// Runs one job in `eom serve-worker`: the request on its stdin, the answer from its
/// stdout, killed at the timeout.
fn run_worker(state: &State, request: &Value) -> Result<Value, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the eom binary: {e}"))?;
    let cpu = state.timeout.as_secs() + 1;
    let mut child = Command::new(exe)
        .args([
            "serve-worker",
            "--memory-mb",
            &state.memory_mb.to_string(),
            "--cpu-seconds",
            &cpu.to_string(),
        ])
        // mimalloc reserves 1 GiB of address space at its first allocation unless told
        // not to, and what it hands out of that reservation escapes the worker's limit
        // (set after the reservation): with none, every segment is its own mapping.
        .env("MIMALLOC_ARENA_RESERVE", "0")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start a worker: {e}"))?;
    let input = request.to_string();
    let mut stdin = child.stdin.take().ok_or("the worker has no stdin")?;
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(input.as_bytes());
    });
    let mut stdout = child.stdout.take().ok_or("the worker has no stdout")?;
    let reader = std::thread::spawn(move || {
        let mut out = Vec::new();
        let _ = (&mut stdout).take(MAX_ANSWER + 1).read_to_end(&mut out);
        out
    });
    let mut stderr = child.stderr.take().ok_or("the worker has no stderr")?;
    let errors = std::thread::spawn(move || {
        let mut out = Vec::new();
        let _ = (&mut stderr).take(64 * 1024).read_to_end(&mut out);
        out
    });
    let deadline = Instant::now() + state.timeout;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() >= deadline => {
                let _ = child.kill();
                let _ = child.wait();
                let _ = (writer.join(), reader.join(), errors.join());
                return Err(format!(
                    "the {} took longer than {} s and was stopped",
                    what(request),
                    state.timeout.as_secs()
                ));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(e) => return Err(format!("cannot wait for the worker: {e}")),
        }
    };
    let _ = writer.join();
    let out = reader.join().unwrap_or_default();
    let err = String::from_utf8_lossy(&errors.join().unwrap_or_default()).into_owned();
    if !status.success() {
        use std::os::unix::process::ExitStatusExt;
        let why = match status.signal() {
            // An allocation beyond the address-space limit aborts.
            Some(6) => format!("ran out of memory (the limit is {} MiB)", state.memory_mb),
            Some(9 | 24) => format!("used more than {cpu} s of processor time"),
            _ if err.contains("memory allocation") => {
                format!("ran out of memory (the limit is {} MiB)", state.memory_mb)
            }
            _ => format!("failed ({status}): {}", err.trim()),
        };
        return Err(format!("the {} {why}", what(request)));
    }
    if out.len() as u64 > MAX_ANSWER {
        return Err(format!("the {}'s answer is larger than {MAX_ANSWER} bytes", what(request)));
    }
    serde_json::from_slice(&out).map_err(|e| format!("the worker's answer is not JSON: {e}"))
}

fn what(request: &Value) -> &'static str {
    match request["job"].as_str() {
        Some("derive") => "derivation",
        _ => "simulation",
    }
}

#[cfg(test)]
mod tests {
    use super::host_allowed;

    #[test]
    fn only_this_servers_own_address_is_answered() {
        let lo = "127.0.0.1".parse().unwrap();
        assert!(host_allowed("127.0.0.1:8421", 8421, lo));
        assert!(host_allowed("localhost:8421", 8421, lo));
        assert!(!host_allowed("localhost:9999", 8421, lo));
        assert!(!host_allowed("evil.example:8421", 8421, lo));
        assert!(!host_allowed("192.0.2.7:8421", 8421, lo));
        assert!(!host_allowed("", 8421, lo));
        let any = "0.0.0.0".parse().unwrap();
        assert!(host_allowed("192.0.2.7:8421", 8421, any));
        assert!(host_allowed("[2001:db8::1]:8421", 8421, any));
        assert!(!host_allowed("evil.example:8421", 8421, any));
    }
}
