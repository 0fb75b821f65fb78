//! Lookups in the `(value, name)` tables of the enums the command line names.

/// The name of `value` in `table` ("" if absent, which the tables' tests rule out).
pub fn name_of<T: PartialEq>(table: &[(T, &'static str)], value: &T) -> &'static str {
    table.iter().find(|(v, _)| v == value).map_or("", |(_, n)| n)
}

/// The value named `name` in `table`, ignoring ASCII case and surrounding spaces.
pub fn find_by_name<T: Copy>(table: &[(T, &'static str)], name: &str) -> Option<T> {
    let name = name.trim();
    table.iter().find(|(_, n)| n.eq_ignore_ascii_case(name)).map(|(v, _)| *v)
}
