//! Every file the page needs, inside the binary: the page itself and KaTeX (MIT, see
//! `assets/web/katex/LICENSE`). Nothing is fetched at run time.

/// A file served at `path`, with its content type.
#[derive(Debug)]
pub struct Asset {
    pub path: &'static str,
    pub mime: &'static str,
    pub body: &'static [u8],
}

macro_rules! web {
    ($path:literal, $mime:literal) => {
        Asset {
            path: concat!("/", $path),
            mime: $mime,
            body: include_bytes!(concat!("../../assets/web/", $path)),
        }
    };
}

macro_rules! font {
    ($name:literal) => {
        Asset {
            path: concat!("/katex/fonts/", $name),
            mime: "font/woff2",
            body: include_bytes!(concat!("../../assets/web/katex/fonts/", $name)),
        }
    };
}

/// The page and its assets, by path.
pub static ASSETS: &[Asset] = &[
    Asset {
        path: "/",
        mime: "text/html; charset=utf-8",
        body: include_bytes!("../../assets/web/index.html"),
    },
    web!("app.js", "text/javascript; charset=utf-8"),
    web!("style.css", "text/css; charset=utf-8"),
    web!("katex/katex.min.js", "text/javascript; charset=utf-8"),
    web!("katex/katex.min.css", "text/css; charset=utf-8"),
    web!("katex/LICENSE", "text/plain; charset=utf-8"),
    font!("KaTeX_AMS-Regular.woff2"),
    font!("KaTeX_Caligraphic-Bold.woff2"),
    font!("KaTeX_Caligraphic-Regular.woff2"),
    font!("KaTeX_Fraktur-Bold.woff2"),
    font!("KaTeX_Fraktur-Regular.woff2"),
    font!("KaTeX_Main-Bold.woff2"),
    font!("KaTeX_Main-BoldItalic.woff2"),
    font!("KaTeX_Main-Italic.woff2"),
    font!("KaTeX_Main-Regular.woff2"),
    font!("KaTeX_Math-BoldItalic.woff2"),
    font!("KaTeX_Math-Italic.woff2"),
    font!("KaTeX_SansSerif-Bold.woff2"),
    font!("KaTeX_SansSerif-Italic.woff2"),
    font!("KaTeX_SansSerif-Regular.woff2"),
    font!("KaTeX_Script-Regular.woff2"),
    font!("KaTeX_Size1-Regular.woff2"),
    font!("KaTeX_Size2-Regular.woff2"),
    font!("KaTeX_Size3-Regular.woff2"),
    font!("KaTeX_Size4-Regular.woff2"),
    font!("KaTeX_Typewriter-Regular.woff2"),
];

/// The asset at `path`, if any.
pub fn find(path: &str) -> Option<&'static Asset> {
    let path = if path == "/index.html" { "/" } else { path };
    ASSETS.iter().find(|a| a.path == path)
}

/// The models offered when none are given on the command line.
pub static EXAMPLES: &[(&str, &str)] = &[
    ("wheel_rod.toml", include_str!("../../../../models/wheel_rod.toml")),
    ("wheel_rod_motor.toml", include_str!("../../../../models/wheel_rod_motor.toml")),
    ("wheel_rod_couple.toml", include_str!("../../../../models/wheel_rod_couple.toml")),
    ("cart_pole.toml", include_str!("../../../../models/cart_pole.toml")),
    ("double_pendulum.toml", include_str!("../../../../models/double_pendulum.toml")),
];

#[cfg(test)]
mod tests {
    #[test]
    fn every_font_the_stylesheet_names_first_is_served() {
        let css = std::str::from_utf8(super::find("/katex/katex.min.css").unwrap().body).unwrap();
        let mut n = 0;
        for rule in css.split("@font-face").skip(1) {
            // The first url of each rule is the WOFF2 a browser asks for.
            let url = rule.split("url(").nth(1).and_then(|u| u.split(')').next()).unwrap();
            assert!(url.ends_with(".woff2"), "{url}");
            assert!(super::find(&format!("/katex/{url}")).is_some(), "{url} is not served");
            n += 1;
        }
        assert_eq!(n, 20);
    }
}
