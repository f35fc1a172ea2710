//! The object encoding module's target class as a decoder input: one learned vector per mask
//! class, shared by the master policy and the flat policy.

use burn::nn::{Embedding, EmbeddingConfig};
use burn::tensor::{Device, Int, Tensor};

use crate::perception::MaskClass;

/// The class embedding of a decoder that reads `width` object values (with `width` 0 the
/// policy reads no object: the embedding is then one wide and unused).
pub fn object_embedding(width: usize, device: &Device) -> Embedding {
    EmbeddingConfig::new(MaskClass::COUNT, width.max(1)).init(device)
}

/// A batch of classes embedded; `None` stays `None` (a policy without the object input).
///
/// # Shapes
///
/// - object: `[batch]`
/// - output: `[batch, width]`
pub fn embed_object(embedding: &Embedding, object: Option<Tensor<1, Int>>) -> Option<Tensor<2>> {
    let width = embedding.weight.dims()[1];
    object.map(|object| {
        let [batch] = object.dims();
        embedding
            .forward(object.reshape([batch, 1]))
            .reshape([batch, width])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::TensorData;

    #[test]
    fn each_class_has_its_own_vector_of_the_decoders_width() {
        let device = Device::default();
        let e = object_embedding(8, &device);
        let classes = Tensor::<1, Int>::from_data(TensorData::new(vec![3i64, 3, 5], [3]), &device);
        let v = embed_object(&e, Some(classes)).expect("embedded");
        assert_eq!(v.dims(), [3, 8]);
        let rows: Vec<f32> = v
            .into_data()
            .convert::<f32>()
            .try_to_vec::<f32>()
            .expect("floats");
        assert_eq!(rows[0..8], rows[8..16], "the same class, the same vector");
        assert_ne!(rows[0..8], rows[16..24]);
        assert!(embed_object(&e, None).is_none());
        assert_eq!(
            object_embedding(0, &device).weight.dims(),
            [MaskClass::COUNT, 1]
        );
    }
}
