//! Untyped DDS access: messages as serialised CDR bytes, for the bag recorder and
//! player, which must carry any type without knowing it.

use bytes::Bytes;
use rustdds::no_key::{Decode, DefaultDecoder, DeserializerAdapter, SerializerAdapter};
use rustdds::RepresentationIdentifier;

/// One message as rosbag2 stores it: the 4-byte CDR encapsulation header
/// (representation id + options) followed by the payload.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawCdr(pub Vec<u8>);

impl RawCdr {
    /// The payload after the encapsulation header.
    pub fn payload(&self) -> &[u8] {
        self.0.get(4..).unwrap_or(&[])
    }
}

/// Decoding error of raw CDR (never happens: any bytes are a raw message).
#[derive(Debug, thiserror::Error)]
#[error("raw CDR: {0}")]
pub struct RawCdrError(String);

/// rustdds adapter reading and writing [`RawCdr`].
pub struct RawCdrAdapter;

const ENCODINGS: [RepresentationIdentifier; 2] = [RepresentationIdentifier::CDR_LE, RepresentationIdentifier::CDR_BE];

impl DeserializerAdapter<RawCdr> for RawCdrAdapter {
    type Error = RawCdrError;
    type Decoded = RawCdr;

    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &ENCODINGS
    }

    fn transform_decoded(decoded: RawCdr) -> RawCdr {
        decoded
    }
}

/// The decoder that keeps the bytes.
#[derive(Clone, Copy)]
pub struct RawCdrDecoder;

impl<'de> Decode<'de, RawCdr> for RawCdrDecoder {
    type Error = RawCdrError;

    fn decode_bytes(self, input_bytes: &'de [u8], encoding: RepresentationIdentifier) -> Result<RawCdr, RawCdrError> {
        let mut v = Vec::with_capacity(input_bytes.len() + 4);
        v.extend_from_slice(&encoding.to_bytes());
        v.extend_from_slice(&[0, 0]);
        v.extend_from_slice(input_bytes);
        Ok(RawCdr(v))
    }
}

impl DefaultDecoder<RawCdr> for RawCdrAdapter {
    type Decoder = RawCdrDecoder;
    const DECODER: RawCdrDecoder = RawCdrDecoder;
}

impl SerializerAdapter<RawCdr> for RawCdrAdapter {
    type Error = RawCdrError;

    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }

    fn to_bytes(value: &RawCdr) -> Result<Bytes, RawCdrError> {
        if value.0.get(..2) != Some(&RepresentationIdentifier::CDR_LE.to_bytes()[..]) {
            return Err(RawCdrError("only little-endian CDR can be republished".into()));
        }
        Ok(Bytes::copy_from_slice(value.payload()))
    }
}

/// A typed message that does not go to or come from CDR.
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    #[error("message shorter than its CDR header")]
    NoHeader,
    #[error("CDR: {0}")]
    Cdr(String),
}

/// Serialises a typed message to rosbag2's raw form (CDR LE with header).
pub fn to_raw<M: serde::Serialize>(msg: &M) -> Result<RawCdr, CdrError> {
    let mut v = vec![0x00, 0x01, 0x00, 0x00];
    let body = cdr_encoding::to_vec::<M, byteorder::LittleEndian>(msg).map_err(|e| CdrError::Cdr(e.to_string()))?;
    v.extend_from_slice(&body);
    Ok(RawCdr(v))
}

/// Deserialises rosbag2's raw form into a typed message.
pub fn from_raw<M: serde::de::DeserializeOwned>(raw: &RawCdr) -> Result<M, CdrError> {
    let header = raw.0.get(..2).ok_or(CdrError::NoHeader)?;
    let payload = raw.payload();
    let r = if header == RepresentationIdentifier::CDR_BE.to_bytes() {
        cdr_encoding::from_bytes::<M, byteorder::BigEndian>(payload)
    } else {
        cdr_encoding::from_bytes::<M, byteorder::LittleEndian>(payload)
    };
    r.map(|(m, _)| m).map_err(|e| CdrError::Cdr(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::sensor_msgs::JointState;

    #[test]
    fn typed_raw_round_trip() {
        let js = JointState { name: vec!["a".into(), "bc".into()], position: vec![1.0, -2.5], ..Default::default() };
        let raw = to_raw(&js).unwrap();
        assert_eq!(&raw.0[..4], &[0, 1, 0, 0]);
        let back: JointState = from_raw(&raw).unwrap();
        assert_eq!(back, js);
    }
}
