//! The configuration hash that checkpoints and campaign manifests store: FNV-1a of the resolved
//! case's canonical JSON. The same case gives the same hash across versions as long as the
//! schema's serialised form is unchanged.

use super::schema::CaseConfig;

/// A stable 64-bit FNV-1a hash of the resolved configuration (canonical JSON).
pub fn config_hash(config: &CaseConfig) -> String {
    let json = serde_json::to_string(config).expect("config serialises");
    format!("{:016x}", fnv1a(json.as_bytes()))
}

/// FNV-1a, 64 bit.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}
