//! The standard library, embedded so that the binary works anywhere. The files are in
//! `stdlib/` at the top of the repository, where users can read and copy them.

pub const FILES: [(&str, &str); 2] = [
    ("stdlib/categories.choreo", include_str!("../../stdlib/categories.choreo")),
    ("stdlib/actions.choreo", include_str!("../../stdlib/actions.choreo")),
];
