pub fn write_pdf(_d: &super::Drawing) -> Vec<u8> {
    Vec::new()
}
