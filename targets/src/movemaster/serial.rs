//! Opening the controller's serial port with the profile's settings
//! (9600 baud, 7 data bits, even parity, 2 stop bits, RTS/CTS on the RV-M1).
//! The one place in phd-targets that touches a device: `phd send` needs it,
//! and the `phd` package stays free of serial-port dependencies.

use super::upload::StreamLink;
use crate::profile::{FlowControl, Parity, Profile};
use serialport::{DataBits, SerialPort, StopBits};
use std::time::Duration;

/// Opens `path` with the profile's serial settings; `timeout` bounds each read.
pub fn open(
    path: &str,
    profile: &Profile,
    timeout: Duration,
) -> Result<StreamLink<Box<dyn SerialPort>>, String> {
    let s = &profile.serial;
    let data_bits = match s.data_bits {
        5 => DataBits::Five,
        6 => DataBits::Six,
        7 => DataBits::Seven,
        8 => DataBits::Eight,
        n => return Err(format!("{n} data bits are not a serial setting")),
    };
    let stop_bits = match s.stop_bits {
        1 => StopBits::One,
        2 => StopBits::Two,
        n => return Err(format!("{n} stop bits are not a serial setting")),
    };
    let parity = match s.parity {
        Parity::None => serialport::Parity::None,
        Parity::Even => serialport::Parity::Even,
        Parity::Odd => serialport::Parity::Odd,
    };
    let flow = match s.flow_control {
        FlowControl::None => serialport::FlowControl::None,
        FlowControl::RtsCts => serialport::FlowControl::Hardware,
        FlowControl::XonXoff => serialport::FlowControl::Software,
    };
    let port = serialport::new(path, s.baud)
        .data_bits(data_bits)
        .stop_bits(stop_bits)
        .parity(parity)
        .flow_control(flow)
        .timeout(timeout)
        .open()
        .map_err(|e| format!("{path}: {e}"))?;
    Ok(StreamLink::new(port, profile))
}
