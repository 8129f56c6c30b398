//! SSP parameter sets (.ssv, SSP 1.0 SystemStructureParameterValues): the presets an FMU
//! carries in resources/, and the calibration a calibrated FMU starts from. Written and
//! read here so that both sides agree on one format (quick-xml reads it: a parameter is
//! `<ssv:Parameter name="..."><ssv:Real value="..."/></ssv:Parameter>`).

use quick_xml::events::Event;
use quick_xml::Reader;

/// The file a calibrated FMU carries in resources/ and applies at instantiation.
pub const CALIBRATION_FILE: &str = "calibration.ssv";

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A parameter set named `name` of `(parameter, value, unit)`.
pub fn write(name: &str, entries: &[(String, f64, &str)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s += &format!(
        "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{}\">\n  <ssv:Parameters>\n",
        escape(name)
    );
    for (parameter, value, unit) in entries {
        let unit = if unit.is_empty() || *unit == "1" { String::new() } else { format!(" unit=\"{}\"", escape(unit)) };
        s += &format!("    <ssv:Parameter name=\"{}\"><ssv:Real value=\"{value:e}\"{unit}/></ssv:Parameter>\n", escape(parameter));
    }
    s += "  </ssv:Parameters>\n</ssv:ParameterSet>\n";
    s
}

/// The Real parameters of a parameter set, in file order; an error names what is wrong.
pub fn read(text: &str) -> Result<Vec<(String, f64)>, String> {
    let mut reader = Reader::from_str(text);
    let mut values = vec![];
    let mut parameter: Option<String> = None;
    loop {
        match reader.read_event().map_err(|e| format!("not an SSP parameter set: {e}"))? {
            Event::Start(e) | Event::Empty(e) if e.local_name().into_inner() == "Parameter" => {
                let name = attribute(&e, "name")?.ok_or("an ssv:Parameter without a name")?;
                parameter = Some(name);
            }
            Event::Start(e) | Event::Empty(e) if e.local_name().into_inner() == "Real" => {
                let name = parameter.take().ok_or("an ssv:Real outside an ssv:Parameter")?;
                let text = attribute(&e, "value")?.ok_or_else(|| format!("{name}: an ssv:Real without a value"))?;
                let value: f64 = text.trim().parse().map_err(|_| format!("{name}: '{text}' is not a number"))?;
                if !value.is_finite() {
                    return Err(format!("{name}: {text} is not finite"));
                }
                values.push((name, value));
            }
            Event::Eof => return Ok(values),
            _ => {}
        }
    }
}

fn attribute(e: &quick_xml::events::BytesStart, key: &str) -> Result<Option<String>, String> {
    for a in e.attributes() {
        let a = a.map_err(|e| format!("not an SSP parameter set: {e}"))?;
        if a.key.local_name().into_inner() == key {
            return a.normalized_value(quick_xml::XmlVersion::Implicit1_0).map(|v| Some(v.into_owned())).map_err(|e| format!("not an SSP parameter set: {e}"));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_is_written_reads_back() {
        let entries = vec![("pump.D".to_string(), 1.38e-6, "m3/rev"), ("a&b".to_string(), -0.5, "1")];
        let text = write("set <1>", &entries);
        assert_eq!(read(&text).unwrap(), vec![("pump.D".to_string(), 1.38e-6), ("a&b".to_string(), -0.5)]);
    }

    #[test]
    fn a_bad_set_is_refused_with_the_reason() {
        assert!(read("<ssv:Parameter name=\"x\"><ssv:Real value=\"abc\"/></ssv:Parameter>").unwrap_err().contains("'abc' is not a number"));
        assert!(read("<ssv:Parameter name=\"x\"><ssv:Real value=\"inf\"/></ssv:Parameter>").unwrap_err().contains("not finite"));
        assert!(read("<ssv:Real value=\"1\"/>").unwrap_err().contains("outside"));
        assert!(read("<a><b></a>").is_err());
    }
}
