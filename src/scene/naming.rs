//! Object names in scene files → categories. Asset libraries name instances
//! `<Model><Variant>_<nn>_<nnn>` (`SofaC_01_001`, `KitchenTable_01_001`); the category is the
//! model name without its variant letter and numbering, in snake case (`sofa`,
//! `kitchen_table`). Synonyms (couch ⇐ sofa) are not here: they are stdlib data.

/// `SofaC_01_001` → `sofa`, `KitchenTable_01_001` → `kitchen_table`, `TVCabinet_01_001` →
/// `tv_cabinet`, `chair.003` → `chair`, `bookcaseClosed` → `bookcase_closed`.
pub fn category_of(instance: &str) -> String {
    // Drop numbering: trailing groups of digits separated by `_`, `.`, `-` or nothing.
    let mut base = instance.trim();
    loop {
        let trimmed = base.trim_end_matches(|c: char| c.is_ascii_digit());
        let trimmed = trimmed.trim_end_matches(['_', '.', '-', ' ']);
        if trimmed.len() == base.len() || trimmed.is_empty() {
            break;
        }
        base = trimmed;
    }
    let words = split_words(base);
    let mut words: Vec<String> = words.into_iter().map(|w| w.to_lowercase()).collect();
    // A trailing single capital letter is a variant (`SofaC`, `ChairA`), not a word.
    if words.len() > 1 && words.last().is_some_and(|w| w.len() == 1) {
        words.pop();
    }
    if words.is_empty() {
        return instance.to_lowercase();
    }
    words.join("_")
}

/// Split `TVCabinet` into `TV`, `Cabinet`; `kitchen_table` into `kitchen`, `table`;
/// `SofaC` into `Sofa`, `C`.
fn split_words(s: &str) -> Vec<String> {
    let chars: Vec<char> = s.chars().collect();
    let mut words = Vec::new();
    let mut cur = String::new();
    for (i, &c) in chars.iter().enumerate() {
        if !c.is_alphanumeric() {
            if !cur.is_empty() {
                words.push(std::mem::take(&mut cur));
            }
            continue;
        }
        let prev = i.checked_sub(1).map(|j| chars[j]);
        let next = chars.get(i + 1).copied();
        let boundary = c.is_uppercase()
            && prev.is_some_and(|p| {
                p.is_lowercase()
                    || p.is_ascii_digit()
                    || (p.is_uppercase() && next.is_some_and(|n| n.is_lowercase()))
            });
        if boundary && !cur.is_empty() {
            words.push(std::mem::take(&mut cur));
        }
        cur.push(c);
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words
}

#[cfg(test)]
mod tests {
    use super::category_of;

    #[test]
    fn asset_library_names_become_snake_case_categories() {
        assert_eq!(category_of("SofaC_01_001"), "sofa");
        assert_eq!(category_of("KitchenTable_01_001"), "kitchen_table");
        assert_eq!(category_of("TVCabinet_01_001"), "tv_cabinet");
        assert_eq!(category_of("ChairA_01_003"), "chair");
        assert_eq!(category_of("NightStand_01_002"), "night_stand");
        assert_eq!(category_of("PortraitA_01"), "portrait");
        assert_eq!(category_of("bookcaseClosed"), "bookcase_closed");
        assert_eq!(category_of("chair.003"), "chair");
        assert_eq!(category_of("AirconditionerA_01_001"), "airconditioner");
        assert_eq!(category_of("TV_01_001"), "tv");
    }
}
