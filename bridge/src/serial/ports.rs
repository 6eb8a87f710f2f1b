//! Which serial ports exist, their USB identities, and finding a board again under a new name.

use anyhow::{Context, Result};
use serialport::{SerialPortType, available_ports};

/// What identifies a USB serial adapter across re-plugs (its device name may change).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UsbId {
    pub vid: u16,
    pub pid: u16,
    pub serial_number: Option<String>,
}

impl std::fmt::Display for UsbId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:04x}:{:04x}", self.vid, self.pid)?;
        if let Some(serial) = &self.serial_number {
            write!(f, " serial {serial}")?;
        }
        Ok(())
    }
}

/// The USB identity of `path` (following symlinks such as /dev/serial/by-id/...), if it is a USB port.
pub fn usb_id_of(path: &str) -> Option<UsbId> {
    let wanted = std::fs::canonicalize(path).ok()?;
    available_ports().ok()?.into_iter().find_map(|port| {
        let same = std::fs::canonicalize(&port.port_name).ok()? == wanted;
        match port.port_type {
            SerialPortType::UsbPort(usb) if same => Some(UsbId {
                vid: usb.vid,
                pid: usb.pid,
                serial_number: usb.serial_number,
            }),
            _ => None,
        }
    })
}

/// The port now carrying the adapter `id`, if one is plugged in.
pub fn find_usb(id: &UsbId) -> Option<String> {
    available_ports()
        .ok()?
        .into_iter()
        .find_map(|port| match port.port_type {
            SerialPortType::UsbPort(usb)
                if usb.vid == id.vid && usb.pid == id.pid && usb.serial_number == id.serial_number =>
            {
                Some(port.port_name)
            }
            _ => None,
        })
}

/// `cobotsense bridge --list-ports`: every port with its USB ids, one per line.
pub fn list_ports() -> Result<()> {
    let ports = available_ports().context("cannot list serial ports")?;
    if ports.is_empty() {
        println!("no serial ports found (is the board plugged in? is the user in the dialout group?)");
    }
    for port in ports {
        let kind = match port.port_type {
            SerialPortType::UsbPort(usb) => {
                let id = UsbId {
                    vid: usb.vid,
                    pid: usb.pid,
                    serial_number: usb.serial_number,
                };
                let names: Vec<String> = [usb.manufacturer, usb.product].into_iter().flatten().collect();
                format!("USB {id} {}", names.join(" "))
            }
            SerialPortType::PciPort => "PCI".to_owned(),
            SerialPortType::BluetoothPort => "Bluetooth".to_owned(),
            SerialPortType::Unknown => "unknown".to_owned(),
        };
        println!("{}\t{}", port.port_name, kind.trim_end());
    }
    Ok(())
}
