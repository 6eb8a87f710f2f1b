//! JSON Schemas of the recorded channels, so Foxglove and other MCAP tools can read the fields.

pub const SERIAL_LINE: &str = r#"{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"cobotsense.SerialLine","description":"One line from a sensor board's serial port, exactly as received (line ending removed)","type":"object","properties":{"line":{"type":"string"},"t_ns":{"type":"integer","description":"host receive time, ns since the Unix epoch"}},"required":["line","t_ns"]}"#;

const HCSR04: &str = r#"{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"cobotsense.Hcsr04","description":"HC-SR04 pair sample with position, D and its error (m); null where not computable","type":"object","properties":{"type":{"const":"hcsr04"},"seq":{"type":["integer","null"]},"t_ns":{"type":"integer"},"t1_us":{"type":["number","null"]},"t2_us":{"type":["number","null"]},"temp_c":{"type":["number","null"]},"temp_assumed":{"type":"boolean"},"d1_m":{"type":["number","null"]},"d2_m":{"type":["number","null"]},"x_m":{"type":["number","null"]},"y_m":{"type":["number","null"]},"D_m":{"type":["number","null"]},"dD_m":{"type":["number","null"]},"valid":{"type":"boolean"},"in_beam":{"type":"boolean"},"problem":{"type":["string","null"]}},"required":["type","t_ns","valid"]}"#;

const TOF: &str = r#"{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"cobotsense.Tof","description":"TOF board sample: nine times of flight and the pose emitter_from_receiver (mm, degrees)","type":"object","properties":{"type":{"const":"tof"},"seq":{"type":"integer"},"t_ns":{"type":"integer"},"tof_us":{"type":"array","items":{"type":"number"},"minItems":9,"maxItems":9},"temp_c":{"type":["number","null"]},"temp_assumed":{"type":"boolean"},"emitter_from_receiver":{"type":["array","null"],"items":{"type":"number"},"minItems":16,"maxItems":16},"xyz_mm":{"type":["array","null"],"items":{"type":"number"}},"rpy_deg":{"type":["array","null"],"items":{"type":"number"}},"rms_mm":{"type":["number","null"]},"sigma_xyz_mm":{"type":["array","null"],"items":{"type":"number"}},"corrected_periods":{"type":"array","items":{"type":"integer"}},"valid":{"type":"boolean"},"problem":{"type":["string","null"]}},"required":["type","seq","t_ns","tof_us","valid"]}"#;

const STATUS: &str = r#"{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"cobotsense.Status","description":"Bridge status: ports, bad lines, drops","type":"object","properties":{"type":{"const":"status"},"t_ns":{"type":"integer"},"source":{"enum":["serial","simulator","replay"]},"level":{"enum":["info","warning","error"]},"message":{"type":"string"},"stream":{"type":["string","null"]},"port":{"type":["string","null"]},"lines_ok":{"type":"integer"},"lines_bad":{"type":"integer"},"dropped":{"type":"integer"}},"required":["type","t_ns","level","message"]}"#;

/// (topic, schema name, schema) of the derived channels.
pub const DERIVED: [(&str, &str, &str); 3] = [
    ("/hcsr04", "cobotsense.Hcsr04", HCSR04),
    ("/tof", "cobotsense.Tof", TOF),
    ("/status", "cobotsense.Status", STATUS),
];
