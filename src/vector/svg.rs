pub fn write_svg(_d: &super::Drawing) -> String {
    String::new()
}
