//! The `key=value` part of the fault and error specs (`KIND@TARGET,key=value,...`):
//! splitting at the commas outside brackets, each key used once, numbers checked
//! against their allowed range, lists in brackets (`errors_um=[1.5,-2,0]`).

/// `key=value` pairs of a spec, each used once.
pub(crate) struct Keys<'a> {
    pairs: Vec<(&'a str, &'a str, bool)>,
}

/// `text` split at the commas that are not inside `[...]` (a list value's own commas).
pub(crate) fn split_top_level(text: &str) -> Vec<&str> {
    let mut parts = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    for (i, ch) in text.char_indices() {
        match ch {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts
}

/// A spec `KIND@HEAD,key=value,...` as (KIND, HEAD, the `key=value` parts), or None
/// without an `@`.
pub(crate) fn split_spec(spec: &str) -> Option<(&str, &str, Vec<&str>)> {
    let (kind, rest) = spec.split_once('@')?;
    let mut parts = split_top_level(rest);
    let head = parts.remove(0);
    Some((kind.trim(), head, parts))
}

impl<'a> Keys<'a> {
    /// The pairs of `parts` (each `key=value`), or what is wrong with one.
    pub(crate) fn from_parts(parts: impl IntoIterator<Item = &'a str>) -> Result<Self, String> {
        let mut pairs = Vec::new();
        for p in parts {
            let (k, v) = p
                .split_once('=')
                .ok_or_else(|| format!("`{p}` is not key=value"))?;
            let k = k.trim();
            if pairs.iter().any(|q: &(&str, &str, bool)| q.0 == k) {
                return Err(format!("key `{k}` given twice"));
            }
            pairs.push((k, v.trim(), false));
        }
        Ok(Self { pairs })
    }

    fn take(&mut self, key: &str) -> Option<&'a str> {
        let p = self.pairs.iter_mut().find(|p| p.0 == key)?;
        p.2 = true;
        Some(p.1)
    }

    /// Whether `key` was given (it is not marked used).
    pub(crate) fn has(&self, key: &str) -> bool {
        self.pairs.iter().any(|p| p.0 == key)
    }

    /// A number in `[lo, hi]`, `default` when absent (None: required).
    pub(crate) fn number(
        &mut self,
        key: &str,
        default: Option<f64>,
        lo: f64,
        hi: f64,
    ) -> Result<f64, String> {
        let Some(v) = self.take(key) else {
            return default.ok_or_else(|| format!("`{key}` is required (in [{lo}, {hi}])"));
        };
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() && (lo..=hi).contains(&x) => Ok(x),
            _ => Err(format!("{key} = {v} is outside [{lo}, {hi}]")),
        }
    }

    /// A list of numbers in `[lo, hi]` written `[a,b,...]`, None when absent.
    pub(crate) fn list(&mut self, key: &str, lo: f64, hi: f64) -> Result<Option<Vec<f64>>, String> {
        let Some(v) = self.take(key) else {
            return Ok(None);
        };
        let inner = v
            .strip_prefix('[')
            .and_then(|s| s.strip_suffix(']'))
            .ok_or_else(|| format!("{key} = {v} is not a list [a,b,...]"))?;
        inner
            .split(',')
            .map(|x| match x.trim().parse::<f64>() {
                Ok(x) if x.is_finite() && (lo..=hi).contains(&x) => Ok(x),
                _ => Err(format!(
                    "{key}: `{}` is not a number in [{lo}, {hi}]",
                    x.trim()
                )),
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// A word among `allowed`, `default` when absent.
    pub(crate) fn word(
        &mut self,
        key: &str,
        default: &'a str,
        allowed: &[&str],
    ) -> Result<&'a str, String> {
        let Some(v) = self.take(key) else {
            return Ok(default);
        };
        if allowed.contains(&v) {
            Ok(v)
        } else {
            Err(format!("{key} = {v} is not one of {}", allowed.join(", ")))
        }
    }

    /// The first key given that no parse asked for.
    pub(crate) fn unused(&self) -> Option<&str> {
        self.pairs.iter().find(|p| !p.2).map(|p| p.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_keep_their_commas_and_bad_values_are_named() {
        let parts = split_top_level("pitch@ring,errors_um=[1, -2.5,0],seed=3");
        assert_eq!(parts, ["pitch@ring", "errors_um=[1, -2.5,0]", "seed=3"]);
        let mut k = Keys::from_parts(parts[1..].iter().copied()).unwrap();
        assert_eq!(
            k.list("errors_um", -10.0, 10.0).unwrap(),
            Some(vec![1.0, -2.5, 0.0])
        );
        assert_eq!(k.unused(), Some("seed"));
        let mut k = Keys::from_parts(["e=[1,x]", "n=7"]).unwrap();
        assert!(k.list("e", 0.0, 5.0).unwrap_err().contains("`x`"));
        assert!(
            k.number("n", None, 0.0, 5.0)
                .unwrap_err()
                .contains("n = 7 is outside [0, 5]")
        );
        assert!(Keys::from_parts(["a=1", "a=2"]).is_err());
    }
}
