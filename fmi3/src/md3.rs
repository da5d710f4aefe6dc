//! TEMPORARY stand-in for `model_description`'s FMI 3.0 API (the lead's
//! `modelDescription/src/fmi3.rs`), with the same names and meaning, so the layer builds and
//! is tested before it lands; removed at the merge.
#![allow(missing_docs, dead_code)]
use model_description::{ModelDescription, Type};

pub enum Fmi3Type {
    Float64,
    Int32,
    Boolean,
    String,
    Enumeration,
}

pub struct Fmi3Variable {
    pub name: String,
    pub value_reference: u32,
    pub ty: Fmi3Type,
    pub elements: std::ops::Range<usize>,
    pub dims: Option<usize>,
}

pub trait Fmi3Description {
    fn fmi3_variables(&self) -> Vec<Fmi3Variable>;
    fn fmi3_instantiation_token(&self) -> String;
}

fn split(name: &str) -> Option<(&str, usize)> {
    let b = name.strip_suffix(']')?;
    let i = b.rfind('[')?;
    Some((&b[..i], b[i + 1..].parse().ok()?))
}

fn ty_of(t: &Type) -> Fmi3Type {
    match t {
        Type::Real { .. } => Fmi3Type::Float64,
        Type::Integer { .. } => Fmi3Type::Int32,
        Type::Boolean { .. } => Fmi3Type::Boolean,
        Type::String { .. } => Fmi3Type::String,
        Type::Enumeration { .. } => Fmi3Type::Enumeration,
    }
}

impl Fmi3Description for ModelDescription {
    fn fmi3_variables(&self) -> Vec<Fmi3Variable> {
        let vs = &self.variables;
        let mut out = Vec::new();
        let mut i = 0;
        while i < vs.len() {
            let mut j = i + 1;
            if let Some((base, 1)) = split(&vs[i].name) {
                while j < vs.len()
                    && split(&vs[j].name) == Some((base, j - i + 1))
                    && vs[j].causality == vs[i].causality
                    && vs[j].variability == vs[i].variability
                    && std::mem::discriminant(&vs[j].ty) == std::mem::discriminant(&vs[i].ty)
                {
                    j += 1;
                }
                out.push(Fmi3Variable { name: base.to_string(), value_reference: i as u32, ty: ty_of(&vs[i].ty), elements: i..j, dims: Some(j - i) });
            } else {
                out.push(Fmi3Variable { name: vs[i].name.clone(), value_reference: i as u32, ty: ty_of(&vs[i].ty), elements: i..j, dims: None });
            }
            i = j;
        }
        out
    }

    fn fmi3_instantiation_token(&self) -> String {
        format!("{{{}}}", self.guid())
    }
}
