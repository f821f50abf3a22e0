//! The kinds of load, joint, contact and shape as tables: each kind is one entry that names its
//! `type`, the keys it requires and those it takes optionally, and what builds it. The
//! checks every family shares (an unknown `type`, keys a kind does not take, keys missing)
//! work from those entries.

use std::ops::Range;

use toml::Spanned;

use super::Loader;
use crate::diag::Diagnostic;
use crate::names::nearest;
use crate::raw::Text;

/// A key of a `[[loads]]`, `[[joints]]`, `[[contacts]]` or `[[shapes]]` table that only some
/// kinds take.
pub(super) trait Key: Copy + Eq + 'static {
    /// The table as written.
    type Raw;
    /// Every key, in the order of the table's fields.
    const ALL: &'static [Self];
    /// The key as written in the file.
    fn name(self) -> &'static str;
    /// Where the key's value is in `raw`, if it is given.
    fn span(self, raw: &Self::Raw) -> Option<Range<usize>>;
    /// How to write the key, for a table that lacks it (`None`: the kind's keys are the hint).
    fn hint(self) -> Option<&'static str>;
}

/// A kind of a family (the loads, the joints, the contacts or the shapes), parsed from a
/// table's `type`.
pub(super) trait Kind: Copy + Eq + 'static {
    /// The keys of the family's tables.
    type Key: Key;
    /// What the family is called in diagnostics: `load`, `joint`, `contact`, `shape`.
    const NOUN: &'static str;
    /// Every kind, in the order diagnostics list them.
    const ALL: &'static [Self];
    /// The kind a table's `type` names, if any.
    fn parse(written: &str) -> Option<Self>;
    /// The `type` that names it.
    fn name(self) -> &'static str;
    /// The keys it requires, in the order a table that lacks them is told.
    fn required(self) -> &'static [Self::Key];
    /// The keys it takes besides those.
    fn optional(self) -> &'static [Self::Key];

    /// Whether a table of this kind may have `key`.
    fn takes(self, key: Self::Key) -> bool {
        self.required().contains(&key) || self.optional().contains(&key)
    }

    /// "a `torque` load takes `on`, `torque` and optionally `reaction`"
    fn keys_taken(self) -> String {
        let list = |keys: &[Self::Key]| {
            keys.iter().map(|k| format!("`{}`", k.name())).collect::<Vec<_>>().join(", ")
        };
        let optional = match self.optional() {
            [] => String::new(),
            keys => format!(" and optionally {}", list(keys)),
        };
        format!("a `{}` {} takes {}{optional}", self.name(), Self::NOUN, list(self.required()))
    }

    /// The keys a table of `kind` requires; for a table whose `type` is unknown, those that
    /// every kind requires.
    fn required_by(kind: Option<Self>) -> Vec<Self::Key> {
        match kind {
            Some(kind) => kind.required().to_vec(),
            None => Self::ALL.first().map_or_else(Vec::new, |first| {
                let every = |key: &Self::Key| Self::ALL.iter().all(|k| k.required().contains(key));
                first.required().iter().copied().filter(every).collect()
            }),
        }
    }

    /// The `type`s of the family, as written.
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|k| k.name()).collect()
    }

    /// For a table of `kind`, what `of` gives it; for a table whose `type` is unknown, what
    /// `of` gives every kind, if they all agree: such a table is still checked that far.
    fn agreed<T: PartialEq>(kind: Option<Self>, of: impl Fn(Self) -> T) -> Option<T> {
        if let Some(kind) = kind {
            return Some(of(kind));
        }
        let mut values = Self::ALL.iter().map(|&k| of(k));
        let first = values.next()?;
        values.all(|v| v == first).then_some(first)
    }
}

/// Declares the keys of a family's tables that only some kinds take: `keys![Key, Raw,
/// Variant(field), Variant(field, "hint"), ...]` makes an enum `Key` with a variant per key,
/// each the field of the raw table `Raw` (whose name is the key as written), with the hint for
/// a table that lacks it if it has one.
macro_rules! keys {
    [$Key:ident, $Raw:ident, $($Variant:ident($field:ident $(, $hint:expr)?)),+ $(,)?] => {
        #[doc = concat!("The keys of a `", stringify!($Raw), "` that only some kinds take.")]
        #[derive(Clone, Copy, PartialEq, Eq, Debug)]
        pub(super) enum $Key {
            $($Variant,)+
        }

        impl $crate::load::kinds::Key for $Key {
            type Raw = $Raw;
            const ALL: &'static [$Key] = &[$($Key::$Variant,)+];

            fn name(self) -> &'static str {
                match self {
                    $($Key::$Variant => stringify!($field),)+
                }
            }

            fn span(self, raw: &$Raw) -> Option<std::ops::Range<usize>> {
                match self {
                    $($Key::$Variant => raw.$field.as_ref().map(|v| v.span()),)+
                }
            }

            fn hint(self) -> Option<&'static str> {
                match self {
                    $($Key::$Variant => $crate::load::kinds::keys!(@hint $($hint)?),)+
                }
            }
        }
    };
    (@hint) => { None };
    (@hint $hint:expr) => { Some($hint) };
}

/// Declares a family's kinds: `kinds![Kind, Key, "noun", Entry, Entry { kind: Kind::Variant,
/// name: "type", required: &[..], optional: &[..], ... }, ...]` makes the enum `Kind` with
/// the variants of the entries, in their order, and its table `Kind::ENTRIES`. Each entry
/// states a kind's `type`, the keys (of `Key`) it requires and those it takes optionally, and
/// the rest of `Entry`, its family's struct: what builds it. This is the one place a kind is
/// declared.
macro_rules! kinds {
    [
        $Kind:ident, $Key:ident, $noun:literal, $Entry:ident,
        $($E:ident { kind: $K:ident::$Variant:ident, $($field:ident: $value:expr),+ $(,)? }),+
        $(,)?
    ] => {
        #[doc = concat!("The `type`s a ", $noun, " may have: the entries of `ENTRIES`.")]
        #[derive(Clone, Copy, PartialEq, Eq, Debug)]
        pub(super) enum $Kind {
            $($Variant,)+
        }

        impl $Kind {
            /// One entry per kind, in the order of the variants.
            const ENTRIES: &[$Entry] = &[$($E { kind: $K::$Variant, $($field: $value,)+ },)+];

            fn entry(self) -> &'static $Entry {
                &Self::ENTRIES[self as usize]
            }
        }

        impl $crate::load::kinds::Kind for $Kind {
            type Key = $Key;
            const NOUN: &'static str = $noun;
            const ALL: &'static [$Kind] = &[$($K::$Variant,)+];

            fn parse(written: &str) -> Option<$Kind> {
                Self::ENTRIES.iter().find(|e| e.name == written).map(|e| e.kind)
            }

            fn name(self) -> &'static str {
                self.entry().name
            }

            fn required(self) -> &'static [$Key] {
                self.entry().required
            }

            fn optional(self) -> &'static [$Key] {
                self.entry().optional
            }
        }
    };
}

pub(super) use {keys, kinds};

impl Loader<'_> {
    /// The kind a table's `type` names; an unknown one is reported, with the nearest type.
    pub(super) fn kind<K: Kind>(&mut self, t: &Text) -> Option<K> {
        let written = t.get_ref().as_str();
        if let Some(kind) = K::parse(written) {
            return Some(kind);
        }
        let types = K::names();
        let help = match nearest(written, types.iter().copied()) {
            Some(n) => format!("did you mean `{n}`? {} types are {}", K::NOUN, types.join(", ")),
            None => format!("{} types are {}", K::NOUN, types.join(", ")),
        };
        let message = format!("unknown {} type `{written}`", K::NOUN);
        self.diags.push(Diagnostic::new(message, t.span()).help(help));
        None
    }

    /// Reports the keys of `table` that its kind does not take and those it requires that are
    /// missing (`what`: the table in the message), unless misspelt (an unknown key reported
    /// already). A table whose `type` is unknown is only checked for the keys every kind
    /// requires. Whether its keys are right.
    pub(super) fn check_keys<K: Kind>(
        &mut self,
        kind: Option<K>,
        table: &Spanned<<K::Key as Key>::Raw>,
        what: &str,
    ) -> bool {
        let (span, raw) = (table.span(), table.get_ref());
        let mut ok = true;
        if let Some(kind) = kind {
            for &key in K::Key::ALL {
                let Some(at) = key.span(raw).filter(|_| !kind.takes(key)) else { continue };
                let owners: Vec<String> = K::ALL
                    .iter()
                    .filter(|k| k.takes(key))
                    .map(|k| format!("`{}`", k.name()))
                    .collect();
                let (noun, key) = (K::NOUN, key.name());
                let message = format!("a `{}` {noun} takes no key `{key}`", kind.name());
                let help = format!(
                    "{}; `{key}` is a key of a {} {noun}",
                    kind.keys_taken(),
                    owners.join(" or ")
                );
                self.diags.push(Diagnostic::new(message, at).help(help));
                ok = false;
            }
        }
        for key in K::required_by(kind) {
            if key.span(raw).is_some() {
                continue;
            }
            ok = false;
            if self.misspelt_in(key.name(), &span) {
                continue; // reported as an unknown key
            }
            let help = match (key.hint(), kind) {
                (Some(hint), _) => hint.to_string(),
                (None, Some(kind)) => kind.keys_taken(),
                (None, None) => super::read::add_key_help(key.name()),
            };
            let message = format!("{what} has no `{}`", key.name());
            self.diags.push(Diagnostic::new(message, span.clone()).help(help));
        }
        ok
    }
}

#[cfg(test)]
mod tests {
    use super::{Key, Kind};
    use crate::load::contacts::ContactType;
    use crate::load::joints::JointType;
    use crate::load::loads::LoadType;
    use crate::load::shapes::ShapeType;

    /// A family's table holds together: each `type` names its kind, no kind has a key twice,
    /// and every key of the family's tables is taken by some kind.
    fn consistent<K: Kind + std::fmt::Debug>() {
        for &kind in K::ALL {
            assert_eq!(K::parse(kind.name()), Some(kind));
            let keys: Vec<K::Key> =
                kind.required().iter().chain(kind.optional()).copied().collect();
            for (k, key) in keys.iter().enumerate() {
                assert!(!keys[..k].contains(key), "{kind:?} has `{}` twice", key.name());
            }
        }
        for &key in K::Key::ALL {
            assert!(K::ALL.iter().any(|k| k.takes(key)), "no {} takes `{}`", K::NOUN, key.name());
        }
    }

    #[test]
    fn tables() {
        consistent::<LoadType>();
        consistent::<JointType>();
        consistent::<ContactType>();
        consistent::<ShapeType>();
    }
}
