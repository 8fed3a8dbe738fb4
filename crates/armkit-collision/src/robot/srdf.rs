//! The `disable_collisions` entries of an SRDF file.

use crate::error::{CollisionError, Result};

/// One `<disable_collisions link1=".." link2=".." reason=".."/>` entry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisabledPair {
    /// First link name.
    pub link1: String,
    /// Second link name.
    pub link2: String,
    /// The `reason` attribute (`Adjacent`, `Never`, `Default`, …), empty if absent.
    pub reason: String,
}

/// Parses the `disable_collisions` entries of an SRDF document.
pub fn parse_disable_collisions(srdf_xml: &str) -> Result<Vec<DisabledPair>> {
    let doc = roxmltree::Document::parse(srdf_xml).map_err(|e| CollisionError::Srdf {
        message: e.to_string(),
    })?;
    let mut out = Vec::new();
    for node in doc
        .descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
    {
        let attr = |name: &str| {
            node.attribute(name)
                .map(str::to_owned)
                .ok_or_else(|| CollisionError::Srdf {
                    message: format!(
                        "disable_collisions at byte {} has no {name} attribute",
                        node.range().start
                    ),
                })
        };
        out.push(DisabledPair {
            link1: attr("link1")?,
            link2: attr("link2")?,
            reason: node.attribute("reason").unwrap_or_default().to_owned(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_pairs_and_rejects_bad_xml() {
        let xml = r#"<robot name="r"><disable_collisions link1="a" link2="b" reason="Adjacent"/>
            <disable_collisions link1="b" link2="c"/></robot>"#;
        let pairs = parse_disable_collisions(xml).unwrap();
        assert_eq!(pairs.len(), 2);
        assert_eq!(pairs[0].reason, "Adjacent");
        assert_eq!(pairs[1].link2, "c");
        assert!(parse_disable_collisions("<robot>").is_err());
        assert!(
            parse_disable_collisions(r#"<robot><disable_collisions link1="a"/></robot>"#).is_err()
        );
    }
}
