"""The paper's cost-map networks: Flat, ED, ED-R, ED-S and ED-R-S.

Input: an RGB frame, float32 [B, 3, 128, 160] in 0..1 (bytes / 255). Each network normalises it
with the training set's per-channel mean and standard deviation (stored in the network, so the
exported ONNX graph takes plain 0..1 pixels). Output: the local cost map in 0..1 (sigmoid),
[B, 128, 160] for the large networks (15 px/m) and [B, 56, 40] for the small ones (8 px/m).
Recurrent networks carry an LSTM state (h, c), each [B, 256].
"""
import torch
from torch import nn

HIDDEN = 256


class Normalise(nn.Module):
    def __init__(self):
        super().__init__()
        self.register_buffer("mean", torch.full((1, 3, 1, 1), 0.5))
        self.register_buffer("std", torch.full((1, 3, 1, 1), 0.25))

    def forward(self, x):
        return (x - self.mean) / self.std


def conv(cin, cout, stride=1, dilation=1):
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride=stride, padding=dilation, dilation=dilation),
        nn.BatchNorm2d(cout),
        nn.ELU(),
    )


def deconv(cin, cout):
    return nn.Sequential(
        nn.ConvTranspose2d(cin, cout, 4, stride=2, padding=1),
        nn.BatchNorm2d(cout),
        nn.ELU(),
    )


class Encoder(nn.Module):
    """128x160 -> 4x5 by five stride-2 convolutions, then a fully connected layer to 256."""

    def __init__(self):
        super().__init__()
        self.norm = Normalise()
        self.convs = nn.Sequential(
            conv(3, 16, 2), conv(16, 32, 2), conv(32, 48, 2), conv(48, 64, 2), conv(64, 96, 2)
        )
        self.fc = nn.Sequential(nn.Linear(96 * 4 * 5, HIDDEN), nn.ELU())

    def forward(self, x):
        return self.fc(self.convs(self.norm(x)).flatten(1))


class Decoder(nn.Module):
    """256 -> a map: a fully connected layer to a small grid, stride-2 transposed convolutions."""

    def __init__(self, large):
        super().__init__()
        if large:
            self.grid, chans = (64, 4, 5), [64, 48, 32, 16, 8]  # 4x5 -> 128x160
        else:
            self.grid, chans = (64, 7, 5), [64, 32, 16]  # 7x5 -> 56x40
        c, h, w = self.grid
        self.fc = nn.Sequential(nn.Linear(HIDDEN, c * h * w), nn.ELU())
        layers = [deconv(a, b) for a, b in zip(chans[:-1], chans[1:])]
        layers.append(nn.ConvTranspose2d(chans[-1], 1, 4, stride=2, padding=1))
        self.deconvs = nn.Sequential(*layers)

    def forward(self, z):
        c, h, w = self.grid
        return torch.sigmoid(self.deconvs(self.fc(z).view(-1, c, h, w))).squeeze(1)


class ED(nn.Module):
    """Single-frame encoder-decoder (ED large output, ED-S small)."""

    recurrent = False

    def __init__(self, large):
        super().__init__()
        self.encoder = Encoder()
        self.bottleneck = nn.Sequential(nn.Linear(HIDDEN, HIDDEN), nn.ELU())
        self.decoder = Decoder(large)

    def forward(self, x):
        return self.decoder(self.bottleneck(self.encoder(x)))


class EDR(nn.Module):
    """Recurrent encoder-decoder: an LSTM replaces the bottleneck (ED-R, ED-R-S)."""

    recurrent = True

    def __init__(self, large):
        super().__init__()
        self.encoder = Encoder()
        self.lstm = nn.LSTMCell(HIDDEN, HIDDEN)
        self.decoder = Decoder(large)

    def forward(self, x, h, c):
        h, c = self.lstm(self.encoder(x), (h, c))
        return self.decoder(h), h, c


class Flat(nn.Module):
    """Fully convolutional with dilated convolutions, output at the input's size (large map)."""

    recurrent = False

    def __init__(self):
        super().__init__()
        self.norm = Normalise()
        self.body = nn.Sequential(
            conv(3, 16, 2), conv(16, 24, 1, 2), conv(24, 24, 1, 4), conv(24, 24, 1, 8),
            conv(24, 24, 1, 16), conv(24, 16, 1, 1),
        )
        self.up = nn.ConvTranspose2d(16, 1, 4, stride=2, padding=1)

    def forward(self, x):
        return torch.sigmoid(self.up(self.body(self.norm(x)))).squeeze(1)


def make(name):
    return {
        "flat": lambda: Flat(),
        "ed": lambda: ED(True),
        "ed-s": lambda: ED(False),
        "ed-r": lambda: EDR(True),
        "ed-r-s": lambda: EDR(False),
    }[name]()


def is_small(name):
    return name.endswith("-s")
