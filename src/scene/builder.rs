//! A glTF document under construction: the JSON (`gltf-json`'s typed root) and the one
//! binary buffer its accessors point into, written out as a GLB container.

use gltf_json as json;
use json::validation::{Checked, USize64};
use json::{accessor, buffer, material, mesh, Index};

use super::SceneError;

/// The JSON root and the bytes of its single buffer (the GLB's `BIN` chunk).
pub(crate) struct GltfBuilder {
    pub(crate) root: json::Root,
    bin: Vec<u8>,
    buffer: Index<buffer::Buffer>,
}

/// Where a buffer view's data goes on the GPU (glTF `bufferView.target`); animation data
/// has none.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Use {
    Vertices,
    Indices,
    Animation,
}

impl GltfBuilder {
    pub(crate) fn new(generator: &str) -> Self {
        let mut root = json::Root {
            asset: json::Asset { generator: Some(generator.to_string()), ..Default::default() },
            ..Default::default()
        };
        let buffer = root.push(buffer::Buffer {
            byte_length: USize64(0),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        GltfBuilder { root, bin: Vec::new(), buffer }
    }

    /// Append `bytes` as a buffer view, 4-byte aligned (glTF requires each vertex element
    /// and each accessor to start on a multiple of its component size; 4 covers all used).
    fn view(&mut self, bytes: &[u8], usage: Use) -> Index<buffer::View> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        let target = match usage {
            Use::Vertices => Some(Checked::Valid(buffer::Target::ArrayBuffer)),
            Use::Indices => Some(Checked::Valid(buffer::Target::ElementArrayBuffer)),
            Use::Animation => None,
        };
        self.root.push(buffer::View {
            buffer: self.buffer,
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target,
            extensions: None,
            extras: Default::default(),
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn accessor(
        &mut self,
        bytes: &[u8],
        usage: Use,
        count: usize,
        component: accessor::ComponentType,
        type_: accessor::Type,
        normalized: bool,
        min_max: Option<(Vec<f32>, Vec<f32>)>,
    ) -> Index<accessor::Accessor> {
        let view = self.view(bytes, usage);
        let (min, max) = match min_max {
            Some((lo, hi)) => (Some(json::Value::from(lo)), Some(json::Value::from(hi))),
            None => (None, None),
        };
        self.root.push(accessor::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(count as u64),
            component_type: Checked::Valid(accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(type_),
            min,
            max,
            name: None,
            normalized,
            sparse: None,
        })
    }

    /// Float vectors of `N` components, with their bounds (required for positions and
    /// animation inputs, harmless elsewhere). `None` when `data` is empty: glTF has no
    /// empty accessor.
    pub(crate) fn floats<const N: usize>(
        &mut self,
        data: &[[f32; N]],
        usage: Use,
    ) -> Option<Index<accessor::Accessor>> {
        if data.is_empty() {
            return None;
        }
        let mut lo = [f32::INFINITY; N];
        let mut hi = [f32::NEG_INFINITY; N];
        let mut bytes = Vec::with_capacity(data.len() * N * 4);
        for v in data {
            for k in 0..N {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
                bytes.extend_from_slice(&v[k].to_le_bytes());
            }
        }
        let type_ = match N {
            1 => accessor::Type::Scalar,
            2 => accessor::Type::Vec2,
            3 => accessor::Type::Vec3,
            _ => accessor::Type::Vec4,
        };
        Some(self.accessor(
            &bytes,
            usage,
            data.len(),
            accessor::ComponentType::F32,
            type_,
            false,
            Some((lo.to_vec(), hi.to_vec())),
        ))
    }

    /// RGBA colours as normalized bytes (`COLOR_0`).
    pub(crate) fn colours(&mut self, data: &[[u8; 4]]) -> Option<Index<accessor::Accessor>> {
        if data.is_empty() {
            return None;
        }
        let bytes: Vec<u8> = data.iter().flatten().copied().collect();
        Some(self.accessor(
            &bytes,
            Use::Vertices,
            data.len(),
            accessor::ComponentType::U8,
            accessor::Type::Vec4,
            true,
            None,
        ))
    }

    /// Triangle indices.
    pub(crate) fn indices(&mut self, data: &[u32]) -> Option<Index<accessor::Accessor>> {
        if data.is_empty() {
            return None;
        }
        let bytes: Vec<u8> = data.iter().flat_map(|i| i.to_le_bytes()).collect();
        Some(self.accessor(
            &bytes,
            Use::Indices,
            data.len(),
            accessor::ComponentType::U32,
            accessor::Type::Scalar,
            false,
            None,
        ))
    }

    /// A plain material: `rgba` (linear), rough, not metallic.
    pub(crate) fn material(&mut self, name: &str, rgba: [f32; 4]) -> Index<material::Material> {
        let blend = rgba[3] < 1.0;
        self.root.push(material::Material {
            name: Some(name.to_string()),
            pbr_metallic_roughness: material::PbrMetallicRoughness {
                base_color_factor: material::PbrBaseColorFactor(rgba),
                metallic_factor: material::StrengthFactor(0.0),
                roughness_factor: material::StrengthFactor(0.8),
                ..Default::default()
            },
            alpha_mode: Checked::Valid(if blend {
                material::AlphaMode::Blend
            } else {
                material::AlphaMode::Opaque
            }),
            double_sided: true,
            ..Default::default()
        })
    }

    /// A mesh of one primitive.
    pub(crate) fn mesh(
        &mut self,
        name: &str,
        mode: mesh::Mode,
        attributes: &[(mesh::Semantic, Index<accessor::Accessor>)],
        indices: Option<Index<accessor::Accessor>>,
        material: Option<Index<material::Material>>,
    ) -> Index<mesh::Mesh> {
        let primitive = mesh::Primitive {
            attributes: attributes.iter().map(|(s, a)| (Checked::Valid(s.clone()), *a)).collect(),
            extensions: None,
            extras: Default::default(),
            indices,
            material,
            mode: Checked::Valid(mode),
            targets: None,
        };
        self.root.push(mesh::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_string()),
            primitives: vec![primitive],
            weights: None,
        })
    }

    /// Make `child` a child of `parent`.
    pub(crate) fn adopt(&mut self, parent: Index<json::Node>, child: Index<json::Node>) {
        if let Some(p) = self.root.nodes.get_mut(parent.value()) {
            p.children.get_or_insert_with(Vec::new).push(child);
        }
    }

    /// The GLB container (glTF 2.0 §4.4): a 12-byte header, the JSON chunk padded with
    /// spaces and the BIN chunk padded with zeros, each to 4 bytes.
    pub(crate) fn into_glb(mut self) -> Result<Vec<u8>, SceneError> {
        if let Some(b) = self.root.buffers.get_mut(self.buffer.value()) {
            b.byte_length = USize64(self.bin.len() as u64);
        }
        let mut json = self.root.to_vec().map_err(|e| SceneError::Json(e.to_string()))?;
        while json.len() % 4 != 0 {
            json.push(b' ');
        }
        let mut bin = self.bin;
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let total = u32::try_from(total).map_err(|_| SceneError::TooLarge(total))?;
        let mut out = Vec::with_capacity(total as usize);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&total.to_le_bytes());
        for (chunk, kind) in [(&json, b"JSON"), (&bin, b"BIN\0")] {
            out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
            out.extend_from_slice(kind);
            out.extend_from_slice(chunk);
        }
        Ok(out)
    }
}
