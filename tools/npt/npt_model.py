#!/usr/bin/env python3
"""PyTorch reference of the NPT pose-transfer network (Wang et al., CVPR 2020).

The architecture of the seed's Tables 1-3 with the details of the authors' released code
(docs/design.md section 5), written for smplsynth's parity tests and benchmark. Module and parameter
names are the official ones, so that `NPT().load_state_dict(torch.load('original_169.model'))`
works, and the state_dict keys are what the C++ reader expects:

    encoder.conv{1,2,3}.{weight,bias}                                  Conv1d 3->64->128->1024
    decoder.conv{1,2,3,4}.{weight,bias}                                Conv1d 1027->1027->513->256->3
    decoder.spadain_block{1,2,3}.conv{1,2,_res}.{weight,bias}          Conv1d C->C
    decoder.spadain_block{1,2,3}.spadain{1,2,_res}.conv_{weight,bias}.{weight,bias}   Conv1d 3->C

Instance norms have no affine parameters (eps 1e-5) and hence no state_dict entries.

Variants:
  original  per-vertex pose features; identity and pose meshes have the same vertex count.
  maxpool   seed C.2: the encoder output is max-pooled over the pose mesh's vertices and repeated
            for every identity vertex; the decoder's first SPAdaIN block skips its instance norms
            (a per-vertex-constant feature would be whitened away). Vertex counts may differ.

Widths are parameters so that small random networks can serve as test fixtures; the defaults are
the full model (6,054,941 parameters).

Inputs: pose (B, 3, Vp) and identity (B, 3, Vi), each centred on its bounding box; output
(B, Vi, 3) in the identity's vertex order, in (-2, 2).
"""

import torch
from torch import nn
from torch.nn import functional as F

FULL_ENCODER = (64, 128, 1024)


def conv1x1(cin, cout):
    return nn.Conv1d(cin, cout, kernel_size=1)


class PoseFeature(nn.Module):
    """encoder: three 1x1 convolutions, each followed by instance norm and ReLU."""

    def __init__(self, widths=FULL_ENCODER, maxpool=False):
        super().__init__()
        c1, c2, c3 = widths
        self.conv1 = conv1x1(3, c1)
        self.conv2 = conv1x1(c1, c2)
        self.conv3 = conv1x1(c2, c3)
        self.norm1 = nn.InstanceNorm1d(c1)
        self.norm2 = nn.InstanceNorm1d(c2)
        self.norm3 = nn.InstanceNorm1d(c3)
        self.maxpool = maxpool

    def forward(self, pose, identity_vertices):
        x = F.relu(self.norm1(self.conv1(pose)))
        x = F.relu(self.norm2(self.conv2(x)))
        x = F.relu(self.norm3(self.conv3(x)))
        if self.maxpool:
            # One feature per mesh, repeated for every identity vertex.
            x = x.max(dim=2, keepdim=True).values.expand(-1, -1, identity_vertices)
        return x


class SPAdaIN(nn.Module):
    """SPAdaIN(x, id) = conv_weight(id) * IN(x) + conv_bias(id); normalize=False skips the IN."""

    def __init__(self, channels, normalize=True):
        super().__init__()
        self.conv_weight = conv1x1(3, channels)
        self.conv_bias = conv1x1(3, channels)
        self.norm = nn.InstanceNorm1d(channels)
        self.normalize = normalize

    def forward(self, x, identity):
        if self.normalize:
            x = self.norm(x)
        return self.conv_weight(identity) * x + self.conv_bias(identity)


class SPAdaINResBlock(nn.Module):
    """spadain1 -> relu -> conv1 -> spadain2 -> relu -> conv2, plus spadain_res -> relu -> conv_res."""

    def __init__(self, channels, normalize=True):
        super().__init__()
        self.spadain1 = SPAdaIN(channels, normalize)
        self.relu = nn.ReLU()
        self.conv1 = conv1x1(channels, channels)
        self.spadain2 = SPAdaIN(channels, normalize)
        self.conv2 = conv1x1(channels, channels)
        self.spadain_res = SPAdaIN(channels, normalize)
        self.conv_res = conv1x1(channels, channels)

    def forward(self, x, identity):
        out = self.conv1(self.relu(self.spadain1(x, identity)))
        out = self.conv2(self.relu(self.spadain2(out, identity)))
        residual = self.conv_res(self.relu(self.spadain_res(x, identity)))
        return out + residual


class Decoder(nn.Module):
    def __init__(self, channels, maxpool=False):
        super().__init__()
        c1, c2, c3 = channels, channels // 2, channels // 4
        # Registered in the official order, so that state_dict keys come out in the same order.
        self.conv1 = conv1x1(c1, c1)
        self.conv2 = conv1x1(c1, c2)
        self.conv3 = conv1x1(c2, c3)
        self.conv4 = conv1x1(c3, 3)
        self.spadain_block1 = SPAdaINResBlock(c1, normalize=not maxpool)
        self.spadain_block2 = SPAdaINResBlock(c2)
        self.spadain_block3 = SPAdaINResBlock(c3)

    def forward(self, x, identity):
        x = self.spadain_block1(self.conv1(x), identity)
        x = self.spadain_block2(self.conv2(x), identity)
        x = self.spadain_block3(self.conv3(x), identity)
        return 2 * torch.tanh(self.conv4(x))


class NPT(nn.Module):
    def __init__(self, encoder_widths=FULL_ENCODER, maxpool=False):
        super().__init__()
        self.encoder = PoseFeature(encoder_widths, maxpool)
        self.decoder = Decoder(encoder_widths[-1] + 3, maxpool)

    def forward(self, pose, identity):
        """pose (B, 3, Vp), identity (B, 3, Vi), both centred -> (B, Vi, 3)."""
        features = self.encoder(pose, identity.shape[2])
        x = torch.cat((features, identity), dim=1)
        return self.decoder(x, identity).transpose(2, 1)


def centre(vertices):
    """vertices (V, 3) -> the same, moved so that the bounding-box centre is at the origin."""
    return vertices - (vertices.min(dim=0).values + vertices.max(dim=0).values) / 2


def parameter_count(model):
    return sum(p.numel() for p in model.parameters())


if __name__ == "__main__":
    full = NPT()
    print("parameters:", parameter_count(full))
    for key, value in full.state_dict().items():
        print(f"{key:56s} {tuple(value.shape)}")
