//! `eom serve` over HTTP: the page and its assets from the binary, the derive and simulate
//! jobs, and every bound (request size, content type, host, simulated time, one job per
//! page, the worker's wall-clock and memory limits) as a clear error.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use serde_json::{Value, json};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A running `eom serve`, stopped when dropped.
struct Server {
    child: Child,
    port: u16,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(args: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(["serve", "--port", "0"])
        .args(args)
        .current_dir(root())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let port = line
        .split("http://127.0.0.1:")
        .nth(1)
        .and_then(|r| r.split('/').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no address in {line:?}"));
    Server { child, port }
}

struct Reply {
    status: u16,
    head: String,
    body: Vec<u8>,
}

impl Reply {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap()
    }
}

fn http(port: u16, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> Reply {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    let mut head = format!(
        "{method} {path} HTTP/1.1\r\nConnection: close\r\nContent-Length: {}\r\n",
        body.len()
    );
    if !headers.iter().any(|h| h.0 == "Host") {
        head.push_str(&format!("Host: 127.0.0.1:{port}\r\n"));
    }
    for (k, v) in headers {
        head.push_str(&format!("{k}: {v}\r\n"));
    }
    head.push_str("\r\n");
    s.write_all(head.as_bytes()).unwrap();
    // The server may answer (and close) before it has read a refused body.
    let _ = s.write_all(body);
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").expect("a reply");
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let status = head.split(' ').nth(1).and_then(|s| s.parse().ok()).unwrap();
    let mut body = raw[split + 4..].to_vec();
    if head.to_ascii_lowercase().contains("transfer-encoding: chunked") {
        body = unchunk(&body);
    }
    Reply { status, head, body }
}

/// The body of a chunked reply: `size in hex CRLF data CRLF …`, ending with size 0.
fn unchunk(mut raw: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let end = raw.windows(2).position(|w| w == b"\r\n").expect("a chunk size");
        let size =
            usize::from_str_radix(std::str::from_utf8(&raw[..end]).unwrap().trim(), 16).unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&raw[end + 2..end + 2 + size]);
        raw = &raw[end + 2 + size + 2..];
    }
}

fn post(port: u16, path: &str, v: &Value, client: &str) -> Reply {
    let body = v.to_string();
    http(
        port,
        "POST",
        path,
        &[("Content-Type", "application/json"), ("X-Eom-Client", client)],
        body.as_bytes(),
    )
}

fn model(name: &str) -> String {
    std::fs::read_to_string(root().join("models").join(name)).unwrap()
}

/// A chain of `n` links, whose derivation takes seconds and hundreds of MB in a debug build.
fn chain(n: usize) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(["model", "chain", "--links", &n.to_string()])
        .output()
        .unwrap();
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn the_page_and_its_assets_come_from_the_binary() {
    let s = serve(&[]);
    let page = http(s.port, "GET", "/", &[], b"");
    assert_eq!(page.status, 200);
    assert!(page.head.contains("text/html"));
    let html = String::from_utf8(page.body).unwrap();
    for asset in ["/app.js", "/style.css", "/katex/katex.min.js", "/katex/katex.min.css"] {
        assert!(html.contains(asset), "{asset}");
        assert_eq!(http(s.port, "GET", asset, &[], b"").status, 200, "{asset}");
    }
    let font = http(s.port, "GET", "/katex/fonts/KaTeX_Main-Regular.woff2", &[], b"");
    assert_eq!(font.status, 200);
    assert!(font.head.contains("font/woff2"));
    assert!(font.body.starts_with(b"wOF2"));
    let csp = page.head.lines().find(|l| l.starts_with("Content-Security-Policy")).unwrap();
    assert!(csp.contains("default-src 'self'"), "{csp}");
    assert_eq!(http(s.port, "GET", "/nothing", &[], b"").status, 404);
    // Another name for this address (DNS rebinding) is refused.
    let evil = http(s.port, "GET", "/", &[("Host", "evil.example:80")], b"");
    assert_eq!(evil.status, 403);
    let models = http(s.port, "GET", "/api/models", &[], b"").json();
    let names: Vec<&str> =
        models["models"].as_array().unwrap().iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(names[..2], ["wheel_rod.toml", "wheel_rod_motor.toml"]);
}

#[test]
fn derive_gives_each_method_and_the_verdict_or_each_diagnostic_at_its_line() {
    let s = serve(&["models/wheel_rod_motor.toml"]);
    let text = model("wheel_rod_motor.toml");
    let a =
        post(s.port, "/api/derive", &json!({"name": "wheel_rod_motor.toml", "text": text}), "a")
            .json();
    assert_eq!(a["ok"], true, "{a}");
    let ids: Vec<&str> =
        a["methods"].as_array().unwrap().iter().map(|m| m["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["lagrange", "newton", "kane"]);
    assert_eq!(a["verdicts"][0]["equal"], true);
    assert_eq!(a["verdicts"][1]["equal"], true);
    let kane = a["verdicts"][1]["text"].as_str().unwrap();
    assert!(kane.starts_with("Lagrange and Kane's method agree"), "{kane}");
    let html = a["methods"][0]["html"].as_str().unwrap();
    assert!(html.contains("<span class=\"math\">"), "math left for KaTeX");
    assert_eq!(a["parameters"][0]["name"], "m_r");
    assert_eq!(a["inputs"][0]["name"], "T");

    let broken = text.replace("mass = \"m_r\"", "mas = \"m_r\"");
    let line = text.lines().position(|l| l == "mass = \"m_r\"").unwrap() + 1;
    let b =
        post(s.port, "/api/derive", &json!({"name": "wheel_rod_motor.toml", "text": broken}), "a")
            .json();
    assert_eq!(b["ok"], false);
    let d = &b["diagnostics"][0];
    assert_eq!((d["line"].as_u64(), d["column"].as_u64()), (Some(line as u64), Some(1)));
    let rendered = d["rendered"].as_str().unwrap();
    assert!(
        rendered.starts_with(&format!("wheel_rod_motor.toml:{line}:1: error: unknown key `mas`")),
        "{rendered}"
    );
    // As the CLI shows it: the same text as `eom derive` prints for that problem.
    let path =
        std::env::temp_dir().join(format!("eom-serve-{}-wheel_rod_motor.toml", std::process::id()));
    std::fs::write(&path, &broken).unwrap();
    let cli = Command::new(env!("CARGO_BIN_EXE_eom")).arg("derive").arg(&path).output().unwrap();
    let cli = String::from_utf8(cli.stderr).unwrap();
    let body = rendered.split_once(": error:").unwrap().1;
    assert!(cli.contains(body), "{cli}\n---\n{rendered}");
}

#[test]
fn simulate_gives_the_plot_and_the_animation_and_bounds_the_time() {
    let s = serve(&[]);
    let text = model("wheel_rod.toml");
    let r = json!({"name": "wheel_rod.toml", "text": text, "inputs": {"T": 1.0}, "parameters": {"m_r": 3.0}, "t_end": 1.0});
    let a = post(s.port, "/api/simulate", &r, "a").json();
    assert_eq!(a["ok"], true, "{a}");
    assert!(a["plot"].as_str().unwrap().starts_with("<svg width=\"900\""));
    assert!(a["animation"].as_str().unwrap().contains("<animate id=\"clock\""));
    assert!(a["final"]["phi"].as_f64().unwrap() < -0.1, "{}", a["final"]);
    // The benchmark model beside it, under the same torque: both in the plot and the
    // animation; a value the other model lacks is left out for it, not an error.
    let both = json!({
        "name": "wheel_rod.toml", "text": text, "inputs": {"T": 1.0}, "t_end": 1.0,
        "compare": {"name": "wheel_rod_motor.toml", "text": model("wheel_rod_motor.toml")},
    });
    let b = post(s.port, "/api/simulate", &both, "a").json();
    assert_eq!(b["ok"], true, "{b}");
    assert!(b["plot"].as_str().unwrap().contains("wheel_rod_motor"));
    let animation = b["animation"].as_str().unwrap();
    assert!(animation.contains("<tspan font-weight=\"bold\">wheel_rod_motor</tspan>"));
    let cart = json!({
        "name": "wheel_rod.toml", "text": text, "parameters": {"m_r": 3.0}, "t_end": 0.5,
        "compare": {"name": "cart_pole.toml", "text": model("cart_pole.toml")},
    });
    assert_eq!(post(s.port, "/api/simulate", &cart, "a").json()["ok"], true);
    let broken =
        json!({"name": "w.toml", "text": text, "compare": {"name": "x.toml", "text": "name = 1"}});
    let e = post(s.port, "/api/simulate", &broken, "a").json();
    assert!(e["error"].as_str().unwrap().starts_with("the compared model: the model has"), "{e}");
    let long = json!({"name": "wheel_rod.toml", "text": text, "t_end": 100.0});
    let e = post(s.port, "/api/simulate", &long, "a").json();
    assert_eq!(e["error"], "the simulated time 100 s is outside (0, 30] s");
    let unknown = json!({"name": "wheel_rod.toml", "text": text, "parameters": {"m": 1.0}});
    let e = post(s.port, "/api/simulate", &unknown, "a").json();
    assert!(e["error"].as_str().unwrap().starts_with("parameters: the model has no `m`"), "{e}");
}

/// A spatial model derives by every method that applies and simulates into the plot; the
/// animation pane says that animations draw planar models.
#[test]
fn a_spatial_model_derives_and_simulates() {
    let s = serve(&[]);
    let r = json!({"name": "rrr_arm.toml", "text": model("rrr_arm.toml"), "inputs": {"T_2": 1.0}, "t_end": 0.5});
    let a = post(s.port, "/api/simulate", &r, "a").json();
    assert_eq!(a["ok"], true, "{a}");
    assert!(a["plot"].as_str().unwrap().contains("q_2"));
    assert!(a["animation"].as_str().unwrap().contains("animations draw planar models"));
    assert!(a["final"]["q_2"].as_f64().unwrap().is_finite(), "{}", a["final"]);
    // Its joints give the Newton–Euler tab its free bodies in space, equal to the others.
    let r = json!({"name": "rrr_arm.toml", "text": model("rrr_arm.toml")});
    let d = post(s.port, "/api/derive", &r, "a").json();
    assert_eq!(d["ok"], true, "{d}");
    let ids: Vec<&str> =
        d["methods"].as_array().unwrap().iter().map(|m| m["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["lagrange", "newton", "kane"]);
    assert!(d["verdicts"].as_array().unwrap().iter().all(|v| v["equal"] == true), "{d}");
    let html = d["methods"][1]["html"].as_str().unwrap();
    assert!(html.contains("Free-body equations") && html.contains("shoulder"), "{html}");
}

#[test]
fn the_animation_draws_a_models_own_shapes() {
    let s = serve(&[]);
    let wheels = |v: &Value| v["animation"].as_str().unwrap().matches("fill=\"#e6e6e6\"").count();
    let text = model("cart_pole_shapes.toml");
    let r = json!({"name": "cart_pole_shapes.toml", "text": text, "t_end": 0.5});
    let a = post(s.port, "/api/simulate", &r, "a").json();
    assert_eq!(a["ok"], true, "{a}");
    assert_eq!(wheels(&a), 2, "the cart's two wheels");
    // Beside the paper's model, whose wheel is its default shape: three wheels.
    let both = json!({
        "name": "wheel_rod.toml", "text": model("wheel_rod.toml"), "t_end": 0.5,
        "compare": {"name": "cart_pole_shapes.toml", "text": text},
    });
    let b = post(s.port, "/api/simulate", &both, "a").json();
    assert_eq!(b["ok"], true, "{b}");
    assert_eq!(wheels(&b), 3);
    // A shape of a body the model does not have is a diagnostic at its line.
    let line = text.lines().position(|l| l == "body = \"pole\"").unwrap() + 1;
    let wrong = text.replace("body = \"pole\"", "body = \"poles\"");
    let r = json!({"name": "cart_pole_shapes.toml", "text": wrong});
    let e = post(s.port, "/api/derive", &r, "a").json();
    assert_eq!(e["ok"], false, "{e}");
    let d = &e["diagnostics"][0];
    assert_eq!((d["line"].as_u64(), d["column"].as_u64()), (Some(line as u64), Some(8)), "{e}");
    assert_eq!(d["message"], "no body named `poles`");
}

#[test]
fn requests_are_bounded() {
    let s = serve(&[]);
    let big = json!({"name": "x.toml", "text": "#".repeat(300 * 1024)}).to_string();
    let r = http(
        s.port,
        "POST",
        "/api/derive",
        &[("Content-Type", "application/json")],
        big.as_bytes(),
    );
    assert_eq!(r.status, 413);
    assert!(r.json()["error"].as_str().unwrap().contains("larger than 262144 bytes"));
    let model = json!({"name": "x.toml", "text": "#".repeat(200 * 1024)});
    let r = post(s.port, "/api/derive", &model, "a");
    assert_eq!(
        (r.status, r.json()["error"].as_str().unwrap()),
        (413, "the model is 204800 bytes, more than the 131072 the server takes")
    );
    let r = http(s.port, "POST", "/api/derive", &[("Content-Type", "text/plain")], b"{}");
    assert_eq!(r.status, 415);
    let r =
        http(s.port, "POST", "/api/derive", &[("Content-Type", "application/json")], b"{not json");
    assert_eq!(r.status, 400);
    let r = http(s.port, "DELETE", "/api/derive", &[], b"");
    assert_eq!(r.status, 405);
}

#[test]
fn a_slow_derivation_is_stopped_and_a_page_runs_one_at_a_time() {
    let s = serve(&["--timeout", "2"]);
    let port = s.port;
    let text = chain(32);
    let slow = json!({"name": "chain.toml", "text": text});
    let first = {
        let slow = slow.clone();
        std::thread::spawn(move || post(port, "/api/derive", &slow, "page-1"))
    };
    std::thread::sleep(Duration::from_millis(400));
    // The same page again while its derivation runs: refused; another page: served.
    let again = post(port, "/api/derive", &slow, "page-1");
    assert_eq!(again.status, 429);
    assert_eq!(again.json()["error"], "a derive job of this page is still running: one at a time");
    let other = post(
        port,
        "/api/derive",
        &json!({"name": "w.toml", "text": model("wheel_rod.toml")}),
        "page-2",
    );
    assert_eq!(other.json()["ok"], true);
    let first = first.join().unwrap();
    assert_eq!(first.status, 422);
    assert_eq!(first.json()["error"], "the derivation took longer than 2 s and was stopped");
    // The server goes on.
    let after = post(
        port,
        "/api/derive",
        &json!({"name": "w.toml", "text": model("wheel_rod.toml")}),
        "page-1",
    );
    assert_eq!(after.json()["ok"], true);
}

/// A 40-link chain derived by both methods needs more than 64 MiB of address space in a
/// debug build (the mass matrix and forcing of its working form, the report's canonical
/// forms), where the worker of `eom serve` starts in less.
#[test]
fn a_derivation_that_needs_too_much_memory_is_stopped() {
    let s = serve(&["--memory-mb", "64", "--timeout", "120"]);
    let r = post(s.port, "/api/derive", &json!({"name": "chain.toml", "text": chain(40)}), "a");
    assert_eq!(r.status, 422);
    assert_eq!(r.json()["error"], "the derivation ran out of memory (the limit is 64 MiB)");
}
