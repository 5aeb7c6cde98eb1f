use super::*;

#[test]
fn scratch() {
    for f in [
        "../missions/search_5_1.xml",
        "../../shared/paper/appendix_a_imav2016.xml",
        "../../shared/corpus/aerostack/d0_first_release_test.xml",
        "../missions/broken/TML0114_condition_after_action.xml",
        "../missions/broken/TML0009_text_in_task.xml",
    ] {
        let text = std::fs::read_to_string(f).unwrap();
        let out = format(&text).unwrap();
        println!("==== {f}\n{out}");
        assert_eq!(format(&out).unwrap(), out);
    }
}
