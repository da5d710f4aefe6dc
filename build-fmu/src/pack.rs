//! Writes one `.fmu` (a zip in the FMI 2.0 or the FMI 3.0 layout) with fixed timestamps.
use model_description::{Causality, ModelDescription, Type};
use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// The FMI version of an FMU: its `modelDescription.xml` and its binaries' platform directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0: `to_xml()`, `binaries/linux64/`.
    Fmi2,
    /// FMI 3.0: `to_fmi3_xml()`, `binaries/x86_64-linux/` (the FMI 3.0 platform tuple).
    Fmi3,
}

impl Version {
    /// The `modelDescription.xml` of `md` in this version.
    pub fn xml(self, md: &ModelDescription) -> String {
        match self {
            Version::Fmi2 => md.to_xml(),
            Version::Fmi3 => md.to_fmi3_xml(),
        }
    }

    /// The platform directory under `binaries/`.
    pub fn platform(self) -> &'static str {
        match self {
            Version::Fmi2 => "linux64",
            Version::Fmi3 => "x86_64-linux",
        }
    }
}

pub fn write_fmu(path: &Path, md: &ModelDescription, so: &Path, root: &Path, docs: &[&str]) -> Result<(), String> {
    write_fmu_version(Version::Fmi2, path, md, so, root, docs)
}

pub fn write_fmu_version(
    version: Version,
    path: &Path,
    md: &ModelDescription,
    so: &Path,
    root: &Path,
    docs: &[&str],
) -> Result<(), String> {
    let lib = stripped(so, &path.with_extension("so.tmp"))?;
    let tmp = path.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut zip = ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::DEFAULT)
        .unix_permissions(0o644);
    let z = |e: zip::result::ZipError| format!("{}: {e}", path.display());
    let add = |zip: &mut ZipWriter<std::fs::File>, name: &str, data: &[u8], mode: u32| -> Result<(), String> {
        zip.start_file(name, opts.unix_permissions(mode)).map_err(z)?;
        zip.write_all(data).map_err(|e| e.to_string())
    };
    add(&mut zip, "modelDescription.xml", version.xml(md).as_bytes(), 0o644)?;
    add(&mut zip, &format!("binaries/{}/{}.so", version.platform(), md.model_identifier), &lib, 0o755)?;
    let mut names = Vec::new();
    for d in docs {
        let src = root.join(d);
        let data = std::fs::read(&src).map_err(|e| format!("documentation {}: {e}", src.display()))?;
        let name = Path::new(d).file_name().unwrap().to_string_lossy().to_string();
        add(&mut zip, &format!("documentation/{name}"), &data, 0o644)?;
        names.push(name);
    }
    add(&mut zip, "documentation/index.html", index_html(version, md, &names).as_bytes(), 0o644)?;
    zip.finish().map_err(z)?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The library without its debug info (`strip --strip-debug`; the release
/// profile keeps it for the workspace's own backtraces), or as built if
/// `strip` is not installed.
fn stripped(so: &Path, tmp: &Path) -> Result<Vec<u8>, String> {
    if !so.is_file() {
        return Err(format!("{}: not found (was the cdylib built?)", so.display()));
    }
    let ok = std::process::Command::new("strip")
        .arg("--strip-debug")
        .arg("-o")
        .arg(tmp)
        .arg(so)
        .status()
        .is_ok_and(|s| s.success());
    let data = std::fs::read(if ok { tmp } else { so }).map_err(|e| format!("{}: {e}", so.display()));
    let _ = std::fs::remove_file(tmp);
    data
}

/// documentation/index.html: what the FMU is, its variables, its documents.
fn index_html(version: Version, md: &ModelDescription, docs: &[String]) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>");
    h.push_str(&esc(md.model_name));
    h.push_str("</title></head><body>\n<h1>");
    h.push_str(&esc(md.model_name));
    h.push_str("</h1>\n<p>");
    h.push_str(&esc(md.description));
    let (fmi, id_name, id) = match version {
        Version::Fmi2 => ("FMI 2.0", "GUID", md.guid()),
        Version::Fmi3 => ("FMI 3.0", "instantiationToken", md.fmi3_instantiation_token()),
    };
    h.push_str(&format!(
        "</p>\n<p>{fmi} co-simulation, modelIdentifier <code>{}</code>, version {}, {id_name} <code>{id}</code>, default step {} s.</p>\n",
        esc(md.model_identifier),
        esc(md.version),
        md.default_experiment.step_size
    ));
    if !docs.is_empty() {
        h.push_str("<h2>Documents</h2>\n<ul>\n");
        for d in docs {
            h.push_str(&format!("<li><a href=\"{0}\">{0}</a></li>\n", esc(d)));
        }
        h.push_str("</ul>\n");
    }
    for (title, causality) in [
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
        ("Parameters", Causality::Parameter),
        ("Calculated parameters", Causality::CalculatedParameter),
        ("Locals", Causality::Local),
    ] {
        let vars: Vec<_> = md.variables.iter().filter(|v| v.causality == causality).collect();
        if vars.is_empty() {
            continue;
        }
        h.push_str(&format!("<h2>{title}</h2>\n<table border=\"1\">\n<tr><th>name</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n"));
        for v in vars {
            let (ty, unit, start) = match &v.ty {
                Type::Real { start, unit, .. } => ("Real", unit.unwrap_or(""), start.map(|s| s.to_string())),
                Type::Integer { start, .. } => ("Integer", "", start.map(|s| s.to_string())),
                Type::Boolean { start } => ("Boolean", "", start.map(|s| s.to_string())),
                Type::String { start } => ("String", "", start.clone()),
                Type::Enumeration { declared_type, start } => (*declared_type, "", start.map(|s| s.to_string())),
            };
            h.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                esc(&v.name),
                esc(ty),
                esc(unit),
                esc(&start.unwrap_or_default()),
                esc(&v.description)
            ));
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body></html>\n");
    h
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::{Builder, Variability};

    fn md() -> ModelDescription {
        let mut b = Builder::new("T", "t_fmu", "a <test>");
        b.parameter_real("k", 1.0, "1/s", "rate & more", Variability::Fixed);
        b.output_real("y", "m", "out");
        b.build()
    }

    /// A fresh folder for the test `name` holding a stand-in library: (folder, library).
    fn scratch(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
        let dir = std::env::temp_dir().join(format!("build-fmu-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let so = dir.join("libt.so");
        std::fs::write(&so, b"not really a library").unwrap();
        (dir, so)
    }

    /// The text of the member `name` of the zip `z`.
    fn member<R: std::io::Read + std::io::Seek>(z: &mut zip::ZipArchive<R>, name: &str) -> String {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut z.by_name(name).unwrap(), &mut text).unwrap();
        text
    }

    #[test]
    fn writes_the_standard_layout_deterministically() {
        let (dir, so) = scratch("test");
        std::fs::write(dir.join("MODEL.md"), b"# model").unwrap();
        let a = dir.join("a.fmu");
        let b = dir.join("b.fmu");
        write_fmu(&a, &md(), &so, &dir, &["MODEL.md"]).unwrap();
        write_fmu(&b, &md(), &so, &dir, &["MODEL.md"]).unwrap();
        let bytes = std::fs::read(&a).unwrap();
        assert_eq!(bytes, std::fs::read(&b).unwrap(), "same input, same bytes");
        let mut z = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
        let names: Vec<String> = z.file_names().map(|n| n.unwrap().to_string()).collect();
        for n in
            ["modelDescription.xml", "binaries/linux64/t_fmu.so", "documentation/index.html", "documentation/MODEL.md"]
        {
            assert!(names.iter().any(|x| x == n), "{n} missing: {names:?}");
        }
        assert_eq!(member(&mut z, "modelDescription.xml"), md().to_xml());
        let so_entry = z.by_name("binaries/linux64/t_fmu.so").unwrap();
        assert_eq!(so_entry.unix_mode().map(|m| m & 0o777), Some(0o755));
        let missing = write_fmu(&a, &md(), &so, &dir, &["NOPE.md"]);
        assert!(missing.unwrap_err().contains("NOPE.md"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn writes_the_fmi3_layout() {
        let (dir, so) = scratch("test3");
        let a = dir.join("a.fmu");
        write_fmu_version(Version::Fmi3, &a, &md(), &so, &dir, &[]).unwrap();
        let mut z = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        let mut names: Vec<String> = z.file_names().map(|n| n.unwrap().to_string()).collect();
        names.sort();
        assert_eq!(names, ["binaries/x86_64-linux/t_fmu.so", "documentation/index.html", "modelDescription.xml"]);
        let xml = member(&mut z, "modelDescription.xml");
        assert_eq!(xml, md().to_fmi3_xml());
        let doc = roxmltree::Document::parse(&xml).unwrap();
        assert_eq!(doc.root_element().attribute("fmiVersion"), Some("3.0"));
        let html = member(&mut z, "documentation/index.html");
        assert!(html.contains("FMI 3.0 co-simulation") && html.contains(&md().fmi3_instantiation_token()));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn index_lists_variables_escaped() {
        let h = index_html(Version::Fmi2, &md(), &["MODEL.md".into()]);
        assert!(h.contains("a &lt;test&gt;") && h.contains("rate &amp; more") && h.contains("href=\"MODEL.md\""));
        assert!(h.contains("<h2>Outputs</h2>") && h.contains("<code>y</code>"));
    }
}
