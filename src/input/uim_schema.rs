// Protobuf messages of the Wacom Universal Ink Model, as far as a stroke reader needs them.
//
// Written by hand from the schemas `UIM_3_1_0.proto` (package UIM_3_1_0) and `will-3.proto`
// (package WacomInkFormat3, UIM 3.0.0), which were recovered from the descriptors embedded in
// Wacom-Developer/universal-ink-library (commit f49a1a97bd544b2bb4140cf7c62013a958c076aa,
// `uim/codec/format/UIM_3_{0,1}_0_pb2.py`):
//
//   Copyright © 2021-present Wacom Authors. All Rights Reserved.
//   Licensed under the Apache License, Version 2.0 (the "License"); you may not use this file
//   except in compliance with the License. You may obtain a copy of the License at
//   http://www.apache.org/licenses/LICENSE-2.0 (full text beside this file in
//   `uim_schema.LICENSE-Apache-2.0.txt`). Unless required by applicable law or agreed to in
//   writing, software distributed under the License is distributed on an "AS IS" BASIS,
//   WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
//
// Modification notice (Apache-2.0 s.4(b)): the messages were transcribed into Rust structs
// for prost's derive; fields a stroke reader does not use are left out (protobuf skips
// unknown fields), enums are read as their int32 values, `string` ids of 3.0.0 are read as
// bytes (the same wire type), and the 3.1.0 oneofs are optional fields of their own tags.

//! The UIM protobuf messages (see the header of this file for their origin and licence).

// Message structs mirror the schema one to one; their fields need no further docs.
#![allow(missing_docs)]

/// `InputData` (3.0.0 and 3.1.0 share field numbers; ids are bytes in 3.1.0 and strings in
/// 3.0.0, read as bytes here).
#[derive(Clone, PartialEq, prost::Message)]
pub struct InputData {
    #[prost(message, optional, tag = "1")]
    pub input_context_data: Option<InputContextData>,
    #[prost(message, repeated, tag = "2")]
    pub sensor_data: Vec<SensorData>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct InputContextData {
    #[prost(message, repeated, tag = "1")]
    pub input_contexts: Vec<InputContext>,
    #[prost(message, repeated, tag = "2")]
    pub ink_input_providers: Vec<InkInputProvider>,
    #[prost(message, repeated, tag = "5")]
    pub sensor_contexts: Vec<SensorContext>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct InputContext {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    #[prost(bytes = "vec", tag = "2")]
    pub environment_id: Vec<u8>,
    #[prost(bytes = "vec", tag = "3")]
    pub sensor_context_id: Vec<u8>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct InkInputProvider {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    /// PEN 0, TOUCH 1, MOUSE 2, CONTROLLER 3.
    #[prost(int32, tag = "2")]
    pub r#type: i32,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct SensorContext {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    #[prost(message, repeated, tag = "2")]
    pub sensor_channels_context: Vec<SensorChannelsContext>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct SensorChannelsContext {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    #[prost(message, repeated, tag = "2")]
    pub channels: Vec<SensorChannel>,
    #[prost(bytes = "vec", tag = "5")]
    pub ink_input_provider_id: Vec<u8>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct SensorChannel {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    /// `will://input/3.0/channel/X` and so on.
    #[prost(string, tag = "2")]
    pub r#type: String,
    /// LENGTH 0, TIME 1, FORCE 2, ANGLE 3, NORMALIZED 4, LOGICAL 5, DIMENSIONLESS 6.
    #[prost(int32, tag = "3")]
    pub metric: i32,
    /// Stored units per SI unit.
    #[prost(double, tag = "4")]
    pub resolution: f64,
    #[prost(float, tag = "5")]
    pub min: f32,
    #[prost(float, tag = "6")]
    pub max: f32,
    /// Decimal digits kept: values are stored times 10^precision.
    #[prost(uint32, tag = "7")]
    pub precision: u32,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct ChannelData {
    #[prost(bytes = "vec", tag = "1")]
    pub sensor_channel_id: Vec<u8>,
    /// The first value absolute, then differences.
    #[prost(sint32, repeated, tag = "2")]
    pub values: Vec<i32>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct SensorData {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    #[prost(bytes = "vec", tag = "2")]
    pub input_context_id: Vec<u8>,
    /// PLANE 0, HOVERING 1, IN_VOLUME 2, VOLUME_HOVERING 3.
    #[prost(int32, tag = "3")]
    pub state: i32,
    #[prost(uint64, tag = "4")]
    pub timestamp: u64,
    #[prost(message, repeated, tag = "5")]
    pub data_channels: Vec<ChannelData>,
}

/// 3.1.0 `InkData`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct InkData31 {
    #[prost(message, repeated, tag = "1")]
    pub strokes: Vec<Stroke31>,
    #[prost(float, tag = "2")]
    pub unit_scale_factor: f32,
    #[prost(message, optional, tag = "3")]
    pub transform: Option<Matrix>,
}

/// A row-major 4 x 4 matrix (`Matrix` in 3.1.0, `Matrix4` in 3.0.0).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Matrix {
    #[prost(float, tag = "1")]
    pub m00: f32,
    #[prost(float, tag = "2")]
    pub m01: f32,
    #[prost(float, tag = "4")]
    pub m03: f32,
    #[prost(float, tag = "5")]
    pub m10: f32,
    #[prost(float, tag = "6")]
    pub m11: f32,
    #[prost(float, tag = "8")]
    pub m13: f32,
}

/// 3.1.0 `Stroke`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Stroke31 {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    #[prost(sint32, tag = "2")]
    pub precisions: i32,
    #[prost(message, optional, tag = "5")]
    pub spline_data: Option<SplineData>,
    #[prost(message, optional, tag = "6")]
    pub spline_compressed: Option<SplineCompressed>,
    #[prost(uint32, tag = "14")]
    pub sensor_data_offset: u32,
    #[prost(bytes = "vec", tag = "15")]
    pub sensor_data_id: Vec<u8>,
    #[prost(uint32, repeated, tag = "16")]
    pub sensor_data_mapping: Vec<u32>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct SplineData {
    #[prost(float, repeated, tag = "1")]
    pub spline_x: Vec<f32>,
    #[prost(float, repeated, tag = "2")]
    pub spline_y: Vec<f32>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct SplineCompressed {
    #[prost(sint32, repeated, tag = "1")]
    pub spline_x: Vec<i32>,
    #[prost(sint32, repeated, tag = "2")]
    pub spline_y: Vec<i32>,
}

/// 3.1.0 `InkStructure`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct InkStructure {
    #[prost(message, optional, tag = "2")]
    pub ink_tree: Option<InkTree>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct InkTree {
    #[prost(string, tag = "1")]
    pub name: String,
    #[prost(message, repeated, tag = "2")]
    pub tree: Vec<Node31>,
}

/// 3.1.0 `Node`: a group (`groupID`) or a stroke (`index` into `InkData.strokes`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Node31 {
    #[prost(uint32, tag = "1")]
    pub depth: u32,
    #[prost(bytes = "vec", optional, tag = "2")]
    pub group_id: Option<Vec<u8>>,
    #[prost(uint32, optional, tag = "3")]
    pub index: Option<u32>,
}

/// 3.0.0 `InkObject`: everything in the one `DATA` chunk.
#[derive(Clone, PartialEq, prost::Message)]
pub struct InkObject30 {
    #[prost(message, optional, tag = "1")]
    pub input_data: Option<InputData>,
    #[prost(message, optional, tag = "2")]
    pub ink_data: Option<InkData30>,
    #[prost(message, repeated, tag = "4")]
    pub ink_tree: Vec<Node30>,
    #[prost(message, optional, tag = "7")]
    pub transform: Option<Matrix>,
}

#[derive(Clone, PartialEq, prost::Message)]
pub struct InkData30 {
    #[prost(message, repeated, tag = "1")]
    pub strokes: Vec<Stroke30>,
}

/// 3.0.0 `Stroke`: plain float arrays.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Stroke30 {
    #[prost(bytes = "vec", tag = "1")]
    pub id: Vec<u8>,
    #[prost(float, repeated, tag = "4")]
    pub spline_x: Vec<f32>,
    #[prost(float, repeated, tag = "5")]
    pub spline_y: Vec<f32>,
    #[prost(uint32, tag = "19")]
    pub sensor_data_offset: u32,
    #[prost(bytes = "vec", tag = "20")]
    pub sensor_data_id: Vec<u8>,
    #[prost(uint32, repeated, tag = "21")]
    pub sensor_data_mapping: Vec<u32>,
}

/// 3.0.0 `Node`: type STROKE_GROUP 0, SENSOR_DATA_GROUP 1, STROKE 2, SENSOR_DATA 3.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Node30 {
    #[prost(uint32, tag = "2")]
    pub depth: u32,
    #[prost(uint32, tag = "3")]
    pub index: u32,
    #[prost(int32, tag = "4")]
    pub r#type: i32,
}
